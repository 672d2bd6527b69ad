// GIVEN a terrain, a scene and a true vehicle state, WHEN a beam is synthesised, THEN its maps
// show what the physics predicts: ground returns at −uᵀv_R, noise statistics, leakage,
// interference, shadowing, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <thread>

#include "radar_test_util.h"
#include "roamer/sim/radar_beam_synthesizer.h"

namespace roamer::sim {
namespace {

using test::kDeg;

// Radar velocity in the radar frame, written out independently of RadarMotion.
Vec3 RadarVelocity(const TruthState& s, const Pose3& T_imu_radar) {
  const Mat3 R_world_radar = s.T_world_imu.R * T_imu_radar.R;
  return R_world_radar.transpose() *
         (s.v_world_mps + s.T_world_imu.R * (s.omega_imu_radps.cross(T_imu_radar.p)));
}

// First terrain intersection of the ray from p along d (unit, world), or nullopt within max_m.
std::optional<Vec3> Intersect(const TerrainModel& t, const Vec3& p, const Vec3& d, double max_m) {
  double prev = 0.0;
  for (double s = 0.05; s < max_m; s += 0.05) {
    const Vec3 q = p + s * d;
    if (q.z() <= t.Height(q.x(), q.y())) {
      double a = prev, b = s;
      for (int i = 0; i < 40; ++i) {
        const double m = 0.5 * (a + b);
        const Vec3 x = p + m * d;
        (x.z() <= t.Height(x.x(), x.y()) ? b : a) = m;
      }
      return p + 0.5 * (a + b) * d;
    }
    prev = s;
  }
  return std::nullopt;
}

struct Peak {
  int r = -1, k = -1;
  float v = 0.0f;
};
Peak PixelPeak(const RadarBeam& b, int pixel) {
  Peak pk;
  const float* m = b.pixel(pixel);
  for (int r = 0; r < b.n_range; ++r)
    for (int k = 0; k < b.n_doppler; ++k)
      if (m[r * b.n_doppler + k] > pk.v) pk = {r, k, m[r * b.n_doppler + k]};
  return pk;
}

double CircularBinDistance(double a, double b, int n) {
  double d = std::fmod(std::abs(a - b), n);
  return std::min(d, n - d);
}

TEST(BeamSynthesizer, GivenNoiseFreeBeamThenPeakOfEachPixelIsAtTruthDoppler) {
  const VehicleParams veh = test::TestVehicle();
  const RadarWaveform& wf = veh.radar_waveform;
  const test::FlatTerrain flat;
  const test::SlopedTerrain sloped(0.04, -0.02);
  const test::BumpyTerrain bumpy;
  struct Case {
    const TerrainModel* terrain;
    TruthState state;
  };
  std::vector<Case> cases = {
      {&flat, test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0})},
      // Turning: the lever arm ω × p_imu_radar adds ~0.5 m/s sideways at the radar.
      {&flat, test::MakeState(flat, 5, 3, 1.1, 0.03, -0.02, 0.7, {10, 0.3, -0.1}, {0.02, -0.05, 0.45})},
      {&sloped, test::MakeState(sloped, 10, -4, 1.0, -0.04, 0.05, -0.4, {6, -0.2, 0.2}, {0.1, 0.2, -0.3})},
      {&bumpy, test::MakeState(bumpy, 20, 10, 1.0, 0.02, 0.03, 0.2, {12, 0, 0.3}, {-0.05, 0.1, 0.2})},
  };
  int checked = 0;
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& cs = cases[ci];
    const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
    const BeamSynthesizer syn(veh, test::CleanParams(), *cs.terrain, scene, 11);
    ASSERT_TRUE(syn.status()) << syn.status().reason;
    const Pose3 T_wr = cs.state.T_world_imu * veh.T_imu_radar;
    const Vec3 vR = RadarVelocity(cs.state, veh.T_imu_radar);
    for (double az_deg : {-40.0, -20.0, 0.0, 16.0, 40.0}) {
      RadarBeam b;
      syn.Synthesize(cs.state, 3, az_deg * kDeg, -2.5 * kDeg, 123, &b);
      ASSERT_EQ(b.n_pixels, 12);
      ASSERT_EQ(b.power.size(), wf.cells_per_beam());
      for (int px = 0; px < 12; ++px) {
        const Vec3 u = RadarBearing(wf.PixelAzimuth(az_deg * kDeg, px), wf.PixelElevation(-2.5 * kDeg, px));
        const auto hit = Intersect(*cs.terrain, T_wr.p, T_wr.R * u, 0.9 * wf.n_range * wf.range_res_m);
        const Peak pk = PixelPeak(b, px);
        if (!hit) continue;
        ASSERT_GT(pk.v, 0.0f) << "case " << ci << " az " << az_deg << " pixel " << px << ": no ground return";
        const double k_pred = wf.BinOfSpeed(-u.dot(vR));
        EXPECT_LE(CircularBinDistance(pk.k, k_pred, wf.n_doppler), 1.0)
            << "case " << ci << " az " << az_deg << " pixel " << px << " peak k " << pk.k << " r " << pk.r
            << " predicted k " << k_pred << " hit range " << (*hit - T_wr.p).norm();
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 200);
}

TEST(BeamSynthesizer, GivenZeroSpeedWithYawRateThenLeverArmSetsTheDoppler) {
  // Standing still but spinning at 1 rad/s: the radar 1.2 m ahead moves 1.2 m/s sideways, so a
  // beam at +40° reads about −1.2 sin 40° m/s ≈ −4.6 bins (not zero).
  const VehicleParams veh = test::TestVehicle();
  const test::FlatTerrain flat;
  const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
  const BeamSynthesizer syn(veh, test::CleanParams(), flat, scene, 1);
  const TruthState s = test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {0, 0, 0}, {0, 0, 1.0});
  RadarBeam b;
  syn.Synthesize(s, 0, 40 * kDeg, -2.5 * kDeg, 0, &b);
  const Peak pk = PixelPeak(b, 5);
  const double k_expect = veh.radar_waveform.BinOfSpeed(-1.2 * std::sin(40.5 * kDeg) * std::cos(7 * kDeg));
  EXPECT_NEAR(pk.k, k_expect, 1.0);
  EXPECT_LT(pk.k, veh.radar_waveform.n_doppler / 2 - 3);
}

// Per pixel, the Doppler column (inside |v| ∈ [0.5, 20] m/s and range bins 6..220) with the most
// cells above a fixed threshold — what a naive detector would pick.
int MostCellsColumn(const RadarBeam& b, int pixel, const RadarWaveform& wf, float threshold, int* count) {
  const float* m = b.pixel(pixel);
  int best = -1, best_n = 0;
  for (int k = 0; k < b.n_doppler; ++k) {
    const double v = std::abs(wf.SpeedOfBin(k));
    if (v < 0.5 || v > 20.0) continue;
    int n = 0;
    for (int r = 6; r < 220; ++r) n += m[r * b.n_doppler + k] > threshold;
    if (n > best_n) best_n = n, best = k;
  }
  *count = best_n;
  return best;
}

TEST(BeamSynthesizer, GivenFullModelThenMostCellsColumnSometimesDiffersAcrossPixels) {
  const VehicleParams veh = test::TestVehicle();
  const RadarWaveform& wf = veh.radar_waveform;
  const test::BumpyTerrain terrain;
  const RadarSimParams params;
  const RadarScene scene = RadarScene::Generate(terrain, test::StraightRoute(terrain, -50, 400), params, 5);
  const BeamSynthesizer syn(veh, params, terrain, scene, 21);
  int beams_disagree = 0, pixels_total = 0, pixels_match = 0;
  const int n_beams = 40;
  for (int n = 0; n < n_beams; ++n) {
    const double x = 5.0 * n;
    const TruthState s = test::MakeState(terrain, x, 0.3 * std::sin(0.2 * n), 1.0, 0.02 * std::sin(n), 0.02 * std::cos(n),
                                         0.0, {8.0 + 0.05 * n, 0, 0}, {0.02, -0.03, 0.05}, 0.0158 * n);
    const ScheduledBeam sb = ScheduleBeam(veh.radar_sweep, n, 0);
    RadarBeam b;
    syn.Synthesize(s, n, sb.azimuth_rad, sb.elevation_rad, sb.stamp_ns, &b);
    const Pose3 T_wr = s.T_world_imu * veh.T_imu_radar;
    (void)T_wr;
    const Vec3 vR = RadarVelocity(s, veh.T_imu_radar);
    std::vector<int> cols;
    for (int px = 0; px < 12; ++px) {
      int cnt = 0;
      const int k = MostCellsColumn(b, px, wf, 8.0f * static_cast<float>(params.noise_floor_power), &cnt);
      if (cnt < 3) continue;
      cols.push_back(k);
      const Vec3 u = RadarBearing(wf.PixelAzimuth(sb.azimuth_rad, px), wf.PixelElevation(sb.elevation_rad, px));
      ++pixels_total;
      pixels_match += std::abs(k - wf.BinOfSpeed(-u.dot(vR))) <= 1.5;
    }
    if (!cols.empty() && *std::max_element(cols.begin(), cols.end()) - *std::min_element(cols.begin(), cols.end()) > 2)
      ++beams_disagree;
  }
  std::printf("beams with disagreeing pixels: %d/%d; pixel columns at truth ±1.5 bins: %d/%d\n", beams_disagree,
              n_beams, pixels_match, pixels_total);
  EXPECT_GE(beams_disagree, 2) << "every pixel agreeing in every beam: the maps are too easy";
  EXPECT_GE(pixels_match, 0.5 * pixels_total) << "the ground no longer dominates: the maps carry no speed";
  EXPECT_GE(pixels_total, 200);
}

TEST(BeamSynthesizer, GivenSameBeamIndexInAnyOrderOrThreadThenIdenticalBytes) {
  const VehicleParams veh = test::TestVehicle();
  const test::BumpyTerrain terrain;
  RadarSimParams params;
  params.interference_probability = 0.5;  // exercise every random stream
  const RadarScene scene = RadarScene::Generate(terrain, test::StraightRoute(terrain, -50, 200), params, 3);
  const BeamSynthesizer a(veh, params, terrain, scene, 99);
  const BeamSynthesizer b(veh, params, terrain, scene, 99);
  auto state = [&](int n) {
    return test::MakeState(terrain, 3.0 * n, 0, 1.0, 0.01 * n, -0.01 * n, 0.1 * n, {7, 0, 0}, {0, 0, 0.1}, 0.0158 * n);
  };
  std::map<int, RadarBeam> first;
  for (int n : {5, 6, 7, 8})
    a.Synthesize(state(n), n, veh.radar_sweep.AzimuthOfBeam(n), -2.5 * kDeg, n, &first[n]);
  for (int n : {8, 5, 7, 6, 5}) {
    RadarBeam x;
    b.Synthesize(state(n), n, veh.radar_sweep.AzimuthOfBeam(n), -2.5 * kDeg, n, &x);
    ASSERT_EQ(x.power.size(), first[n].power.size());
    EXPECT_EQ(0, std::memcmp(x.power.data(), first[n].power.data(), x.power.size() * sizeof(float))) << "beam " << n;
  }
  // Two threads at once, each on its own beams.
  RadarBeam t6, t7;
  std::thread th1([&] { a.Synthesize(state(6), 6, veh.radar_sweep.AzimuthOfBeam(6), -2.5 * kDeg, 6, &t6); });
  std::thread th2([&] { a.Synthesize(state(7), 7, veh.radar_sweep.AzimuthOfBeam(7), -2.5 * kDeg, 7, &t7); });
  th1.join();
  th2.join();
  EXPECT_EQ(0, std::memcmp(t6.power.data(), first[6].power.data(), t6.power.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(t7.power.data(), first[7].power.data(), t7.power.size() * sizeof(float)));
  // Another seed is another beam.
  const BeamSynthesizer c(veh, params, terrain, scene, 100);
  RadarBeam y;
  c.Synthesize(state(5), 5, veh.radar_sweep.AzimuthOfBeam(5), -2.5 * kDeg, 5, &y);
  EXPECT_NE(0, std::memcmp(y.power.data(), first[5].power.data(), y.power.size() * sizeof(float)));
}

double RowSum(const RadarBeam& b, int row_of_pixels) {
  double s = 0.0;
  for (int c = 0; c < 4; ++c) {
    const float* m = b.pixel(row_of_pixels * 4 + c);
    s += std::accumulate(m, m + b.n_range * b.n_doppler, 0.0);
  }
  return s;
}

TEST(BeamSynthesizer, GivenPitchUpOverFlatGroundThenTopRowSeesNoGround) {
  const VehicleParams veh = test::TestVehicle();
  const test::FlatTerrain flat;
  const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
  RadarSimParams p = test::CleanParams();
  const BeamSynthesizer clean(veh, p, flat, scene, 1);
  p.antenna_sidelobes_enabled = true;
  const BeamSynthesizer with_sidelobes(veh, p, flat, scene, 1);
  // Nose up 10°: the top row (0° in the radar frame, mounted 2° down) looks 8° above the horizon.
  const TruthState up = test::MakeState(flat, 0, 0, 1.0, 0, -10 * kDeg, 0, {8, 0, 0}, {0, 0, 0});
  const TruthState level = test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0});
  RadarBeam b_up, b_level;
  clean.Synthesize(up, 0, 0.0, -2.5 * kDeg, 0, &b_up);
  clean.Synthesize(level, 0, 0.0, -2.5 * kDeg, 0, &b_level);
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(PixelPeak(b_up, c).v, 0.0f) << "pitched-up top row pixel " << c << " has ground clutter";
    EXPECT_GT(PixelPeak(b_level, c).v, 3.0f) << "level top row pixel " << c << " should see ground";
  }
  // Even the bottom row looks 3° above the horizon (−5° − 2° + 10°): with the main lobe only the
  // beam sees next to no ground at all.
  EXPECT_LT(RowSum(b_up, 2), 1e-4 * RowSum(b_level, 2));
  // With antenna sidelobes the near ground below the vehicle leaks in (as on a real radar), but
  // beyond 10 m the top row sees nothing above half the noise floor, where level it sees
  // the ground well above the floor.
  with_sidelobes.Synthesize(up, 0, 0.0, -2.5 * kDeg, 0, &b_up);
  with_sidelobes.Synthesize(level, 0, 0.0, -2.5 * kDeg, 0, &b_level);
  auto max_beyond = [](const RadarBeam& b, int pixel, int r0) {
    const float* m = b.pixel(pixel);
    return *std::max_element(m + r0 * b.n_doppler, m + b.n_range * b.n_doppler);
  };
  for (int c = 0; c < 4; ++c) {
    EXPECT_LT(max_beyond(b_up, c, 21), 0.5f) << c;
    EXPECT_GT(max_beyond(b_level, c, 21), 3.0f) << c;
  }
}

TEST(BeamSynthesizer, GivenCrestAheadThenGroundBeyondItIsShadowed) {
  const VehicleParams veh = test::TestVehicle();
  const test::CrestTerrain crest(15.0, 0.3);  // falls away at 17° past x = 15 m
  const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
  const BeamSynthesizer syn(veh, test::CleanParams(), crest, scene, 1);
  const TruthState s = test::MakeState(crest, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0});
  RadarBeam b;
  syn.Synthesize(s, 0, 0.0, -2.5 * kDeg, 0, &b);
  const double radar_x = (s.T_world_imu * veh.T_imu_radar).p.x();
  const int crest_bin = static_cast<int>((15.0 - radar_x) / veh.radar_waveform.range_res_m);
  double before = 0.0, after = 0.0;
  for (int px = 0; px < 12; ++px) {
    const float* m = b.pixel(px);
    for (int r = 0; r < b.n_range; ++r)
      for (int k = 0; k < b.n_doppler; ++k) {
        if (r <= crest_bin) before += m[r * b.n_doppler + k];
        if (r > crest_bin + 2) after += m[r * b.n_doppler + k];
      }
  }
  EXPECT_GT(before, 100.0);
  EXPECT_LT(after, 1e-3 * before) << "ground behind the crest is lit";
}

TEST(BeamSynthesizer, GivenNoiseOnlyThenExponentialCellsAroundAFloorVaryingByPixelAndTime) {
  const VehicleParams veh = test::TestVehicle();
  const test::FlatTerrain flat;
  RadarSimParams p = test::CleanParams();
  p.noise_enabled = true;
  p.clutter_enabled = false;
  const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
  const BeamSynthesizer syn(veh, p, flat, scene, 4);
  const TruthState s = test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0}, 3.0);
  RadarBeam b;
  syn.Synthesize(s, 0, 0.0, -2.5 * kDeg, 0, &b);
  std::vector<double> floors;
  for (int px = 0; px < 12; ++px) {
    const double f = syn.NoiseFloor(px, 3.0);
    floors.push_back(f);
    const float* m = b.pixel(px);
    // Rows beyond the near-range tilt: cell / floor is Exp(1): mean 1, variance 1, P(>x) = e^-x.
    double sum = 0, sum2 = 0;
    int above3 = 0, n = 0;
    for (int r = 100; r < 256; ++r)
      for (int k = 0; k < b.n_doppler; ++k) {
        const double x = m[r * b.n_doppler + k] / f;
        sum += x;
        sum2 += x * x;
        above3 += x > 3.0;
        ++n;
      }
    const double mean = sum / n, var = sum2 / n - mean * mean;
    EXPECT_NEAR(mean, 1.0, 0.02) << px;
    EXPECT_NEAR(var, 1.0, 0.06) << px;
    EXPECT_NEAR(static_cast<double>(above3) / n, std::exp(-3.0), 0.005) << px;
  }
  const auto [mn, mx] = std::minmax_element(floors.begin(), floors.end());
  EXPECT_GT(*mx / *mn, 1.3) << "floor should vary between pixels";
  EXPECT_GT(std::abs(syn.NoiseFloor(0, 3.0) / syn.NoiseFloor(0, 8.0) - 1.0), 0.02) << "floor should vary in time";
  EXPECT_LT(syn.NoiseFloor(0, 3.0) / syn.NoiseFloor(0, 3.0158), 1.01) << "but slowly";
}

TEST(BeamSynthesizer, GivenLeakageThenZeroRangeBandAndZeroDopplerRidge) {
  const VehicleParams veh = test::TestVehicle();
  const test::FlatTerrain flat;
  RadarSimParams p = test::CleanParams();
  p.noise_enabled = true;
  p.clutter_enabled = false;
  p.leakage_enabled = true;
  const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
  const BeamSynthesizer syn(veh, p, flat, scene, 4);
  const TruthState s = test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0});
  RadarBeam b;
  syn.Synthesize(s, 0, 0.0, -2.5 * kDeg, 0, &b);
  const int nd = b.n_doppler, k0 = nd / 2;
  for (int px = 0; px < 12; ++px) {
    const float* m = b.pixel(px);
    EXPECT_GT(m[k0], 1e3 * syn.NoiseFloor(px, 1.0)) << "zero-range leakage";
    double band = 0, far = 0, ridge = 0, side = 0;
    for (int k = 0; k < nd; ++k) band += m[k], far += m[150 * nd + k];
    for (int r = 20; r < 120; ++r) ridge += m[r * nd + k0], side += m[r * nd + k0 + 20];
    EXPECT_GT(band, 5.0 * far) << "band across Doppler at range bin 0";
    EXPECT_GT(ridge, 2.5 * side) << "zero-Doppler ridge";
  }
}

TEST(BeamSynthesizer, GivenInterferenceThenARowOrColumnIsRaisedInSomePixels) {
  const VehicleParams veh = test::TestVehicle();
  const test::FlatTerrain flat;
  RadarSimParams p = test::CleanParams();
  p.noise_enabled = true;
  p.clutter_enabled = false;
  p.interference_enabled = true;
  p.interference_probability = 1.0;
  p.interference_inr_min_db = 10.0;
  p.interference_inr_max_db = 12.0;
  const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
  const BeamSynthesizer syn(veh, p, flat, scene, 4);
  const TruthState s = test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0});
  int rows = 0, cols = 0;
  for (uint64_t n = 0; n < 10; ++n) {
    RadarBeam b;
    syn.Synthesize(s, n, 0.0, -2.5 * kDeg, 0, &b);
    int hit_pixels = 0;
    for (int px = 0; px < 12; ++px) {
      const float* m = b.pixel(px);
      const double f = syn.NoiseFloor(px, 1.0);
      bool hit = false;
      for (int r = 0; r < b.n_range && !hit; ++r) {
        double sum = 0;
        for (int k = 0; k < b.n_doppler; ++k) sum += m[r * b.n_doppler + k];
        if (sum / b.n_doppler > 5.0 * f) hit = true, ++rows;
      }
      for (int k = 0; k < b.n_doppler && !hit; ++k) {
        double sum = 0;
        for (int r = 0; r < b.n_range; ++r) sum += m[r * b.n_doppler + k];
        if (sum / b.n_range > 5.0 * f) hit = true, ++cols;
      }
      hit_pixels += hit;
    }
    EXPECT_GE(hit_pixels, 1) << "beam " << n;
  }
  EXPECT_GT(rows + cols, 10);
}

TEST(BeamSynthesizer, GivenOneReflectorThenItsReturnIsAtItsRangeAndDoppler) {
  const VehicleParams veh = test::TestVehicle();
  const RadarWaveform& wf = veh.radar_waveform;
  const test::FlatTerrain flat;
  RadarSimParams p = test::CleanParams();
  p.clutter_enabled = false;
  p.objects_enabled = true;
  p.rock.swerling = 0;
  StaticReflector rock;
  rock.p_world_m = Vec3(30.0, 8.0, 0.3);
  rock.rcs_m2 = 1.0;
  rock.radius_m = 0.1;
  rock.kind = 0;
  const RadarScene scene = RadarScene::FromObjects({rock}, {}, -50, -50, 50, 50, 7);
  const BeamSynthesizer syn(veh, p, flat, scene, 4);
  const TruthState s = test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0});
  const Pose3 T_wr = s.T_world_imu * veh.T_imu_radar;
  const Vec3 d = T_wr.R.transpose() * (rock.p_world_m - T_wr.p);
  const double az = std::atan2(d.y(), d.x()), el = std::asin(d.z() / d.norm());
  RadarBeam b;
  syn.Synthesize(s, 0, az - wf.PixelAzimuth(0.0, 1), el - wf.PixelElevation(0.0, 4), 0, &b);
  const Peak pk = PixelPeak(b, 5);  // pixel (row 1, col 1) points at the rock
  EXPECT_NEAR(pk.r, d.norm() / wf.range_res_m, 1.0);
  EXPECT_NEAR(pk.k, wf.BinOfSpeed(-(d.normalized()).dot(RadarVelocity(s, veh.T_imu_radar))), 1.0);
  // SNR: 61 dB at 10 m for 1 m², R^-4, split over at most 2×2 cells.
  const double expect = std::pow(10.0, 6.1) * std::pow(10.0 / d.norm(), 4);
  EXPECT_GT(pk.v, 0.25 * expect);
  EXPECT_LE(pk.v, 1.01 * expect);
}

TEST(BeamSynthesizer, GivenInvalidParamsThenStatusSaysWhyAndBeamIsEmpty) {
  const VehicleParams veh = test::TestVehicle();
  const test::FlatTerrain flat;
  RadarSimParams p;
  p.range_exponent = 1.0;
  const BeamSynthesizer syn(veh, p, flat, RadarScene(), 1);
  EXPECT_FALSE(syn.status());
  EXPECT_NE(syn.status().reason.find("range_exponent"), std::string::npos);
  RadarBeam b;
  syn.Synthesize(TruthState{}, 0, 0, 0, 0, &b);
  EXPECT_EQ(b.n_pixels, 0);
  EXPECT_TRUE(b.power.empty());
}

TEST(BeamSynthesizer, GivenNonFiniteStateThenEmptyBeamNotGarbage) {
  const VehicleParams veh = test::TestVehicle();
  const test::FlatTerrain flat;
  const RadarScene scene = RadarScene::FromObjects({}, {}, -50, -50, 50, 50, 7);
  const BeamSynthesizer syn(veh, RadarSimParams(), flat, scene, 1);
  TruthState s = test::MakeState(flat, 0, 0, 1.0, 0, 0, 0, {8, 0, 0}, {0, 0, 0});
  s.v_world_mps.x() = std::nan("");
  RadarBeam b;
  syn.Synthesize(s, 0, 0.0, -2.5 * kDeg, 0, &b);
  EXPECT_EQ(b.n_pixels, 0);
  EXPECT_TRUE(b.power.empty());
  s.v_world_mps.x() = 8.0;
  syn.Synthesize(s, 0, std::numeric_limits<double>::infinity(), -2.5 * kDeg, 0, &b);
  EXPECT_TRUE(b.power.empty());
  syn.Synthesize(s, 0, 0.0, -2.5 * kDeg, 0, &b);
  EXPECT_EQ(b.power.size(), veh.radar_waveform.cells_per_beam());
}

TEST(BeamSchedule, GivenBeamIndexThenTimeIsIndexTimesPeriodAndAzimuthFromSweep) {
  RadarSweep sw;
  const ScheduledBeam b = ScheduleBeam(sw, 25, 1'000'000'000);
  EXPECT_DOUBLE_EQ(b.t_s, 25 * 0.0158);
  EXPECT_EQ(b.stamp_ns, 1'000'000'000 + 395'000'000);
  EXPECT_DOUBLE_EQ(b.azimuth_rad, sw.AzimuthOfBeam(25));
  EXPECT_DOUBLE_EQ(b.elevation_rad, sw.elevation_rad);
  EXPECT_EQ(BeamCount(sw, 0.0158 * 100), 101u);
  EXPECT_EQ(BeamCount(sw, -1.0), 0u);
}

}  // namespace
}  // namespace roamer::sim
