// Accuracy of the radar DSP on a simulated drive (fixed seed): the dataset fixture default_s1
// (tests/sim CMakeLists: FIXTURES_SETUP dataset_default_s1), beams synthesised by roamer_sim
// through the driver's simulation source, processed with the shipped config/radar_driver.yaml.
// Truth: v_d = −u(az, el)ᵀ v_R at the beam centre, v_R the radar velocity at the dwell centre.
// Targets: ≥ 90 % of beams accepted while driving faster than 2 m/s, RMS error of the
// accepted radial speeds ≤ 0.2 m/s, outliers (> 3 Doppler bins off) ≤ 1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "beam_source.h"
#include "roamer/config/radar_yaml.h"
#include "roamer/radar/beam_processor.h"
#include "roamer/radar/beam_validator.h"

namespace roamer {
namespace {

TEST(RadarSimAccuracy, DefaultScenarioSeed1) {
  radar::RadarSourceParams sp;
  sp.kind = radar::BeamSourceKind::kSimulation;
  sp.dataset_dir = std::string(ROAMER_BINARY_DIR) + "/datasets/default_s1";
  sp.rate_factor = 0.0;
  auto src = radar_driver::SimBeamSource::Open(sp);
  ASSERT_TRUE(src) << src.reason;
  const config::ParamReader reader =
      config::ParamReader::FromFile(std::string(ROAMER_CONFIG_DIR) + "/radar_driver.yaml");
  const radar::RadarProcessorParams params = config::LoadRadarProcessor(reader.Child("radar"));
  const RadarWaveform& wf = (*src)->vehicle().radar_waveform;
  radar::BeamProcessor proc(params, wf);
  radar::BeamValidator validator(wf);

  const uint64_t n = (*src)->beam_count();
  ASSERT_GT(n, 1000u);
  // Every 13th beam (13 is prime to the 40-beam sweep period, so all azimuths are visited).
  const uint64_t step = 13;
  int driving = 0, accepted_driving = 0, outliers = 0, accepted = 0;
  double sq = 0.0;
  std::map<RadarRejectReason, int> reasons;
  RadarBeam beam;
  for (uint64_t i = 0; i < n; i += step) {
    (*src)->SynthesizeBeam(i, &beam);
    ASSERT_TRUE(validator.Check(beam).ok()) << "beam " << i;
    const RadarVelocityMeasurement m = proc.Process(beam);
    const Vec3 v_R = (*src)->TruthRadarVelocity(i);
    const double truth = -RadarBearing(beam.azimuth_rad, beam.elevation_rad).dot(v_R);
    const bool is_driving = v_R.norm() > 2.0;
    if (!is_driving) continue;
    ++driving;
    if (!m.valid) {
      ++reasons[m.reason];
      continue;
    }
    ++accepted_driving;
    ++accepted;
    const double err = m.radial_speed_mps - truth;
    if (std::abs(err) > 3.0 * wf.doppler_res_mps) {
      ++outliers;
    } else {
      sq += err * err;
    }
  }
  ASSERT_GT(driving, 100);
  const double share = static_cast<double>(accepted_driving) / driving;
  const double rms = accepted - outliers > 0 ? std::sqrt(sq / (accepted - outliers)) : 0.0;
  const double outlier_rate = accepted ? static_cast<double>(outliers) / accepted : 0.0;
  std::printf("radar sim accuracy (default_s1, every %llu-th of %llu beams): driving beams %d, "
              "accepted %.1f %%, RMS error (inliers) %.3f m/s, outliers > 3 bins %.2f %% (%d)\n",
              static_cast<unsigned long long>(step), static_cast<unsigned long long>(n), driving,
              100.0 * share, rms, 100.0 * outlier_rate, outliers);
  for (const auto& [r, c] : reasons) std::printf("  rejected %s: %d\n", ToString(r), c);
  RecordProperty("accepted_share", std::to_string(share));
  RecordProperty("rms_mps", std::to_string(rms));
  RecordProperty("outlier_rate", std::to_string(outlier_rate));
  EXPECT_GE(share, 0.90);
  EXPECT_LE(rms, 0.20);
  EXPECT_LE(outlier_rate, 0.01);
}

}  // namespace
}  // namespace roamer
