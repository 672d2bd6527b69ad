// roamer_radar_eval: the radar figures of a radar pass against the simulator's truth.
//   beams, accepted (share of beams with a velocity while driving faster than 2 m/s),
//   accepted RMS error of the radial speed (truth: −uᵀ v_R at the beam centre bearing),
//   outlier rate (accepted beams more than 3 Doppler bins off).
//   roamer_radar_eval --dataset DIR --radar-log FILE [--json OUT] [--config config/radar_driver.yaml]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "beam_source.h"
#include "offline_inputs.h"
#include "roamer/config/radar_yaml.h"

using namespace roamer;

int main(int argc, char** argv) {
  std::string dataset, log, json, config = std::string(ROAMER_DEFAULT_CONFIG_DIR) + "/radar_driver.yaml";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--dataset")) dataset = argv[i + 1];
    else if (!std::strcmp(argv[i], "--radar-log")) log = argv[i + 1];
    else if (!std::strcmp(argv[i], "--json")) json = argv[i + 1];
    else if (!std::strcmp(argv[i], "--config")) config = argv[i + 1];
  }
  if (dataset.empty() || log.empty()) {
    std::fprintf(stderr, "usage: roamer_radar_eval --dataset DIR --radar-log FILE [--json OUT]\n");
    return 1;
  }
  try {
    const auto radar = offline::ReadRadarLog(log);
    radar::RadarSourceParams sp;
    sp.kind = radar::BeamSourceKind::kSimulation;
    sp.dataset_dir = dataset;
    auto src = radar_driver::SimBeamSource::Open(sp);
    if (!src) throw std::runtime_error(src.reason);
    const double bin = (*src)->vehicle().radar_waveform.doppler_res_mps;
    size_t moving = 0, accepted_moving = 0, accepted = 0, outliers = 0;
    double se = 0.0, se_in = 0.0;
    for (const auto& r : radar) {
      const Vec3 v_R = (*src)->TruthRadarVelocity(r.seq);
      if (v_R.norm() > 2.0) {
        ++moving;
        accepted_moving += r.valid;
      }
      if (!r.valid) continue;
      ++accepted;
      const double truth = -RadarBearing(r.azimuth_rad, r.elevation_rad).dot(v_R);
      const double e = r.radial_speed_mps - truth;
      se += e * e;
      if (std::abs(e) > 3.0 * bin) ++outliers;
      else se_in += e * e;
    }
    const double rms = accepted ? std::sqrt(se / accepted) : NAN;
    const double rms_in = accepted > outliers ? std::sqrt(se_in / (accepted - outliers)) : NAN;
    const double share = moving ? static_cast<double>(accepted_moving) / moving : NAN;
    const double outlier_rate = accepted ? static_cast<double>(outliers) / accepted : NAN;
    std::printf("radar: %zu beams, %zu accepted; moving > 2 m/s: %zu beams, %.1f%% accepted; accepted RMS error %.3f m/s "
                "(%.3f m/s without the outliers); outliers (> 3 bins) %.2f%%\n", radar.size(), accepted, moving, 100 * share, rms,
                rms_in, 100 * outlier_rate);
    if (!json.empty()) {
      std::ofstream o(json);
      o << "{\"beams\": " << radar.size() << ", \"accepted\": " << accepted << ", \"moving_beams\": " << moving
        << ", \"accepted_share_moving\": " << share << ", \"accepted_rms_error_mps\": " << rms << ", \"accepted_rms_error_inliers_mps\": " << rms_in
        << ", \"outlier_rate\": " << outlier_rate << "}\n";
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_radar_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}
