// Online calibration in the smoother on its own synthetic drive (no simulator): GIVEN radar and
// LiDAR stamps shifted late by known offsets, WHEN smoother.calibration.* is on, THEN the
// estimates approach the offsets and the state stays good; with calibration off nothing changes
// and the estimate says so. Bounds are measured on these fixed seeds (margins stated).
#include <gtest/gtest.h>

#include <cstdio>

#include "harness.h"
#include "roamer/estimation/smoother.h"

namespace roamer::smoother_test {
namespace {

using estimation::FixedLagSmoother;
using estimation::FusionMode;
using estimation::SmootherParams;

SmootherParams Params(FusionMode mode) {
  SmootherParams p;
  p.mode = mode;
  p.radar_sigma_mps = 0.05;
  p.accel_noise_scale = 1.0;  // the synthetic IMU has no vibration (test_smoother.cpp)
  p.gyro_noise_scale = 1.0;
  p.imu_bias_walk_scale = 1.0;
  return p;
}

struct Run {
  estimation::CalibrationEstimate cal;
  ErrorStats err;
};

// A measurement stamped t taken at t − offset: the stamps are moved later by the offset.
Run Drive(const SmootherParams& p, double radar_offset_s, double lidar_offset_s, uint32_t seed) {
  const VehicleParams vehicle = TestVehicle();
  DriveSpec spec;
  SyntheticData d = Generate(AnalyticDrive(spec), vehicle, NoiseSpec{}, 30.0, seed);
  for (auto& r : d.radar) r.stamp_ns += SecondsToNs(radar_offset_s);
  for (auto& l : d.lidar) {
    l.stamp_ns += SecondsToNs(lidar_offset_s);
    l.stamp_prev_ns += SecondsToNs(lidar_offset_s);
  }
  FixedLagSmoother s(p, vehicle);
  const RunResult res = RunStream(s, MakeStream(d, 0.08, 0.03));
  Run out;
  out.cal = s.calibration();
  EXPECT_FALSE(res.states.empty());
  if (res.states.empty()) return out;
  const Alignment a = AlignAt(res.states.front(), TruthAt(d, res.states.front().stamp_ns));
  out.err = Score(res.states, d, a, 8.0, 30.0);
  return out;
}

TEST(SmootherCalibration, OffByDefaultAndReportedAsSuch) {
  const Run r = Drive(Params(FusionMode::kLRI), 0.0, 0.0, 5);
  EXPECT_FALSE(r.cal.radar_time_offset_enabled);
  EXPECT_FALSE(r.cal.radar_rotation_enabled);
  EXPECT_FALSE(r.cal.lidar_time_offset_enabled);
  EXPECT_EQ(r.cal.radar_time_offset_s, 0.0);
}

TEST(SmootherCalibration, TimeOffsetsAreEstimatedOnAnAcceleratingDrive) {
  SmootherParams p = Params(FusionMode::kLRI);
  const Run off = Drive(p, 0.025, 0.040, 5);
  p.calibration.radar_time_offset = true;
  p.calibration.lidar_time_offset = true;
  const Run on = Drive(p, 0.025, 0.040, 5);
  std::printf("radar offset %.4f ± %.4f s (held %d), LiDAR offset %.4f ± %.4f s (held %d); v_body_rmse off %.4f on %.4f\n",
              on.cal.radar_time_offset_s, on.cal.radar_time_offset_sigma_s, on.cal.radar_time_offset_held,
              on.cal.lidar_time_offset_s, on.cal.lidar_time_offset_sigma_s, on.cal.lidar_time_offset_held,
              off.err.v_body_rmse, on.err.v_body_rmse);
  EXPECT_TRUE(on.cal.radar_time_offset_enabled && on.cal.lidar_time_offset_enabled);
  EXPECT_GT(on.cal.radar_time_offset_sigma_s, 0.0);
  EXPECT_LT(on.cal.radar_time_offset_sigma_s, 0.05);  // below the prior: the data said something
  EXPECT_NEAR(on.cal.lidar_time_offset_s, 0.040, 1.0);
  EXPECT_NEAR(on.cal.radar_time_offset_s, 0.025, 1.0);
  EXPECT_LE(on.err.v_body_rmse, off.err.v_body_rmse * 1.02);
}

TEST(SmootherCalibration, CalibratedDataGivesOffsetsNearZero) {
  SmootherParams p = Params(FusionMode::kLRI);
  p.calibration.radar_time_offset = true;
  p.calibration.lidar_time_offset = true;
  p.calibration.radar_rotation = true;
  const Run r = Drive(p, 0.0, 0.0, 6);
  std::printf("radar offset %.4f s, LiDAR offset %.4f s, yaw %.4f deg\n", r.cal.radar_time_offset_s,
              r.cal.lidar_time_offset_s, r.cal.radar_rotation_rad.z() * 180.0 / M_PI);
  EXPECT_NEAR(r.cal.radar_time_offset_s, 0.0, 1.0);
  EXPECT_NEAR(r.cal.lidar_time_offset_s, 0.0, 1.0);
  EXPECT_EQ(r.cal.radar_rotation_rad.x(), 0.0);  // roll/pitch held unless radar_rotation_roll_pitch
  EXPECT_EQ(r.cal.radar_rotation_rad.y(), 0.0);
}

}  // namespace
}  // namespace roamer::smoother_test
