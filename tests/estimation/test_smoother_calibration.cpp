// Online calibration in the smoother on its own synthetic drive (no simulator): GIVEN radar and
// LiDAR stamps shifted late by known offsets, WHEN smoother.calibration.* is on, THEN the
// estimates approach the offsets and the state stays good; with calibration off nothing changes
// and the estimate says so. Bounds are measured on these fixed seeds (margins stated).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.h"
#include "roamer/core/time.h"
#include "roamer/estimation/smoother.h"

namespace roamer::smoother_test {
namespace {

using estimation::FixedLagSmoother;
using estimation::FusionMode;
using estimation::SmootherParams;

SmootherParams Params(FusionMode mode) { return SyntheticDriveParams(mode); }

struct CalRun {
  estimation::CalibrationEstimate cal;
  ErrorStats err;
};

// A measurement stamped t taken at t − offset(t): the stamps are moved later by the offset, which
// is offset + drift · t (t the drive time the measurement was taken at).
CalRun Drive(const SmootherParams& p, double radar_offset_s, double lidar_offset_s, uint32_t seed,
             double radar_drift_s_per_s = 0.0, double lidar_drift_s_per_s = 0.0,
             const DriveSpec& spec = DriveSpec{}) {
  const VehicleParams vehicle = TestVehicle();
  SyntheticData d = Generate(AnalyticDrive(spec), vehicle, NoiseSpec{}, 30.0, seed);
  auto shift = [](int64_t stamp_ns, double offset_s, double drift_s_per_s) {
    return stamp_ns + SecondsToNs(offset_s + drift_s_per_s * TimeOf(stamp_ns));
  };
  for (auto& r : d.radar) r.stamp_ns = shift(r.stamp_ns, radar_offset_s, radar_drift_s_per_s);
  for (auto& l : d.lidar) {
    l.stamp_ns = shift(l.stamp_ns, lidar_offset_s, lidar_drift_s_per_s);
    l.stamp_prev_ns = shift(l.stamp_prev_ns, lidar_offset_s, lidar_drift_s_per_s);
  }
  FixedLagSmoother s(p, vehicle);
  const RunResult res = RunStream(s, MakeStream(d, 0.08, 0.03));
  CalRun out;
  out.cal = s.calibration();
  EXPECT_FALSE(res.states.empty());
  if (res.states.empty()) return out;
  const Alignment a = AlignAt(res.states.front(), TruthAt(d, res.states.front().stamp_ns));
  out.err = Score(res.states, d, a, 8.0, 30.0);
  return out;
}

TEST(SmootherCalibration, OffByDefaultAndReportedAsSuch) {
  const CalRun r = Drive(Params(FusionMode::kLRI), 0.0, 0.0, 5);
  EXPECT_FALSE(r.cal.radar_time_offset_enabled);
  EXPECT_FALSE(r.cal.radar_rotation_enabled);
  EXPECT_FALSE(r.cal.lidar_time_offset_enabled);
  EXPECT_EQ(r.cal.radar_time_offset_s, 0.0);
}

TEST(SmootherCalibration, TimeOffsetsAreEstimatedOnAnAcceleratingDrive) {
  SmootherParams p = Params(FusionMode::kLRI);
  const CalRun off = Drive(p, 0.025, 0.040, 5);
  p.calibration.radar_time_offset = true;
  p.calibration.lidar_time_offset = true;
  const CalRun on = Drive(p, 0.025, 0.040, 5);
  std::printf("radar offset %.4f ± %.4f s (held %d), LiDAR offset %.4f ± %.4f s (held %d); v_body_rmse off %.4f on %.4f\n",
              on.cal.radar_time_offset_s, on.cal.radar_time_offset_sigma_s, on.cal.radar_time_offset_held,
              on.cal.lidar_time_offset_s, on.cal.lidar_time_offset_sigma_s, on.cal.lidar_time_offset_held,
              off.err.v_body_rmse, on.err.v_body_rmse);
  EXPECT_TRUE(on.cal.radar_time_offset_enabled && on.cal.lidar_time_offset_enabled);
  EXPECT_GT(on.cal.radar_time_offset_sigma_s, 0.0);
  EXPECT_LT(on.cal.radar_time_offset_sigma_s, 0.05);  // below the prior: the data said something
  // Measured (seed 5): radar 25.2 ± 0.9 ms, LiDAR 43.4 ± 2.3 ms; body-velocity RMSE 0.077 m/s
  // without calibration, 0.021 with it. Bounds: the 2 ms for the radar, 2σ for the LiDAR.
  EXPECT_NEAR(on.cal.radar_time_offset_s, 0.025, 0.002);
  EXPECT_NEAR(on.cal.lidar_time_offset_s, 0.040, 0.006);
  // ... and that 2σ is the smoother's own: the estimate agrees with its reported σ (2.3 ms here).
  EXPECT_LE(std::abs(on.cal.lidar_time_offset_s - 0.040), 2.0 * on.cal.lidar_time_offset_sigma_s);
  EXPECT_LT(on.cal.lidar_time_offset_sigma_s, 0.004);
  EXPECT_LT(on.err.v_body_rmse, 0.5 * off.err.v_body_rmse);
}

TEST(SmootherCalibration, CalibratedDataGivesOffsetsNearZero) {
  SmootherParams p = Params(FusionMode::kLRI);
  p.calibration.radar_time_offset = true;
  p.calibration.lidar_time_offset = true;
  p.calibration.radar_rotation = true;
  const CalRun r = Drive(p, 0.0, 0.0, 6);
  std::printf("radar offset %.4f s, LiDAR offset %.4f ± %.4f s, yaw %.4f deg\n", r.cal.radar_time_offset_s,
              r.cal.lidar_time_offset_s, r.cal.lidar_time_offset_sigma_s, r.cal.radar_rotation_rad.z() * 180.0 / M_PI);
  // Measured (seed 6, gcc): −0.4 ms, 0.3 ± 2.3 ms, 0.016°. A clang build draws another noise
  // realisation (the drive's noise vectors draw in the compiler's argument order). The LiDAR
  // offset's σ on this drive is ~2.3 ms (the accelerating case above): bound 2σ, as there.
  EXPECT_NEAR(r.cal.radar_time_offset_s, 0.0, 0.002);
  EXPECT_NEAR(r.cal.lidar_time_offset_s, 0.0, 0.006);
  EXPECT_LE(std::abs(r.cal.lidar_time_offset_s), 2.0 * r.cal.lidar_time_offset_sigma_s);  // σ 2.3 ms
  EXPECT_LT(r.cal.lidar_time_offset_sigma_s, 0.004);
  EXPECT_NEAR(r.cal.radar_rotation_rad.z(), 0.0, 0.2 * M_PI / 180.0);
  EXPECT_EQ(r.cal.radar_rotation_rad.x(), 0.0);  // roll/pitch held unless radar_rotation_roll_pitch
  EXPECT_EQ(r.cal.radar_rotation_rad.y(), 0.0);
}

TEST(SmootherCalibration, RandomWalkFollowsADriftingOffset) {
  // GIVEN radar and LiDAR offsets that ramp from 0 by 1 ms/s and a drive that accelerates at 2–6 s
  // and brakes to a stop at 22–26 s (the offsets are 24 ms in the middle of the braking), WHEN the
  // offsets are estimated as constants, THEN the radar offset lags the ramp (the prior keeps the
  // early, small offset); WITH the random walk (1 ms/√s) the marginalisation prior forgets it and
  // the estimate follows. After the stop the offsets are held (no acceleration).
  SmootherParams p = Params(FusionMode::kLRI);
  p.calibration.radar_time_offset = true;
  p.calibration.lidar_time_offset = true;
  const double drift = 1e-3, t_braking = 24.0;
  DriveSpec spec;
  spec.stop_at_s = 22.0;
  const CalRun constant = Drive(p, 0.0, 0.0, 5, drift, drift, spec);
  p.calibration.radar_time_offset_random_walk_s_per_sqrt_s = 1e-3;
  p.calibration.lidar_time_offset_random_walk_s_per_sqrt_s = 1e-3;
  const CalRun walk = Drive(p, 0.0, 0.0, 5, drift, drift, spec);
  std::printf("offsets in the braking %.4f s; constant: radar %.4f LiDAR %.4f; walk: radar %.4f ± %.4f LiDAR %.4f ± %.4f\n",
              drift * t_braking, constant.cal.radar_time_offset_s, constant.cal.lidar_time_offset_s,
              walk.cal.radar_time_offset_s, walk.cal.radar_time_offset_sigma_s, walk.cal.lidar_time_offset_s,
              walk.cal.lidar_time_offset_sigma_s);
  // Measured (seed 5): constant radar 12.2 ms, LiDAR 15.8 ms; walk radar 22.3 ± 2.3 ms, LiDAR
  // 17.8 ± 3.5 ms. The LiDAR offset has too little information on this drive (σ 3.5 ms) to show the
  // difference, so only the radar's is asserted: the constant lags by more than 8 ms, the walk is
  // within 1.5σ (3.5 ms) of the offset in the braking.
  EXPECT_LT(constant.cal.radar_time_offset_s, drift * t_braking - 0.008);
  EXPECT_NEAR(walk.cal.radar_time_offset_s, drift * t_braking, 0.0035);
  EXPECT_GT(walk.cal.radar_time_offset_s, constant.cal.radar_time_offset_s + 0.005);
}

}  // namespace
}  // namespace roamer::smoother_test
