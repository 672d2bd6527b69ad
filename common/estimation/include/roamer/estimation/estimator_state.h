#pragma once
// The estimator's output: one navigation state with its uncertainty, at IMU rate (propagated from
// the newest optimised node) or at optimisation rate (the smoothed newest node).
//
// Covariance conventions (match idl/State.idl so the service converter only copies):
//   pose_covariance_rot_pos: 6x6 over the tangent [δθ (rad, right/body perturbation R·Exp(δθ));
//                            δp (m, world frame, p + δp)] — the PoseManifold's tangent, in its order.
//   velocity_covariance_world: 3x3 over δv in the world frame [m²/s²].
#include <cstdint>

#include "roamer/core/lie.h"

namespace roamer::estimation {

/// Which sensors the smoother fuses (the only difference between the modes is the active factors).
enum class FusionMode : uint8_t {
  kLI = 0,   ///< LiDAR + IMU (no radar)
  kRI = 1,   ///< radar + IMU (no LiDAR)
  kLRI = 2,  ///< LiDAR + radar + IMU
};
const char* ToString(FusionMode m);

/// What the estimate is currently built from (reported in State.mode; values match idl/State.idl).
enum class OutputMode : uint8_t {
  kInitialising = 0,
  kImuOnly = 1,
  kLI = 2,
  kRI = 3,
  kLRI = 4,
};
const char* ToString(OutputMode m);

/// Flag bits (values match idl/State.idl STATE_FLAG_*).
enum StateFlags : uint32_t {
  kFlagStandstill = 1,
  kFlagLidarDropout = 2,
  kFlagLidarDegraded = 4,
  kFlagRadarDropout = 8,
  kFlagRestartedFromPrior = 16,
  kFlagInMotionInit = 64,        ///< initialised in motion from radar speeds, no prior (new frame)
  kFlagSmoothed = 32,
  // What the estimate is built from and whether it keeps up (smoother_status.h, degradation.h):
  kFlagRadarFused = 128,         ///< a radar beam sampled in the last 0.5 s was fused (inside its gate)
  kFlagLidarFused = 256,         ///< a LiDAR scan ending in the last 0.5 s was fused (inside its gate)
  kFlagBehind = 512,             ///< the input backlog / wait or the last solve is beyond its bound
  kFlagEstimatorDegraded = 1024, ///< degradation level > 0: fewer iterations, skipped solves or decimated radar
};

struct EstimatorState {
  int64_t stamp_ns = 0;          ///< IMU sample time of this state (host clock) [ns]
  Pose3 T_world_imu;             ///< IMU pose in the world frame (z up, gravity −z)
  Vec3 v_world_mps = Vec3::Zero();         ///< IMU velocity w.r.t. world, world frame [m/s]
  Vec3 accel_bias_mps2 = Vec3::Zero();     ///< accelerometer bias, IMU frame [m/s²]
  Vec3 gyro_bias_radps = Vec3::Zero();     ///< gyroscope bias, IMU frame [rad/s]
  Vec3 omega_imu_radps = Vec3::Zero();     ///< bias-corrected angular rate, IMU frame [rad/s]
  double gravity_mps2 = 9.80665;           ///< gravity magnitude in use [m/s²]
  Mat6 pose_covariance_rot_pos = Mat6::Identity();     ///< see file comment [rad², m²]
  Mat3 velocity_covariance_world = Mat3::Identity();   ///< world frame [m²/s²]
  OutputMode mode = OutputMode::kInitialising;
  uint32_t flags = 0;            ///< StateFlags bits

  /// Velocity in the IMU frame (x forward, y left, z up) [m/s].
  Vec3 v_imu_mps() const { return T_world_imu.R.transpose() * v_world_mps; }
};

}  // namespace roamer::estimation
