#pragma once
// The onboard LiDAR-inertial odometry's output: absolute poses T_odom_lidar at the LiDAR rate.
//
// The odometry frame is the LiDAR frame at the first scan: T_world_odom = T_world_lidar(t_first),
// with T_world_lidar = T_world_imu · T_imu_lidar (vehicle.yaml). It is therefore not gravity
// aligned when the vehicle starts on a slope, and it differs from the world frame by the
// extrinsic (the LiDAR is yawed 90° on the vehicle).
//
// Error model, after how map-based LIO behaves:
//  - a drifting chain: each true increment Δ = T_prev⁻¹ T_curr is reported with its translation
//    scaled by (1 + s), s = s₀ + random walk in distance; a yaw drift about the odometry vertical
//    (rate b_ψ + random walk, per metre) and a small rotation random walk per √m enter the chain,
//    so later translations follow the wrong heading; height drifts by b_z per metre.
//    Magnitude: order 1 % of distance over the default drive.
//  - per-pose registration jitter (rotation and translation, not accumulating) and roll/pitch
//    error bounded by gravity (a clamped random walk).
//  - rare outliers: a registration jump that persists in the chain (Poisson in time).
//  - the scenario's degradations: under-reported translation, freeze, slide, dropout.
//  - output latency (mean ± uniform jitter); the stamp written is the scan's sample time.
#include <cstdint>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/sim/drive.h"
#include "roamer/sim/scenario.h"

namespace roamer::sim {

struct LidarOdometrySample {
  double t_s = 0.0;           ///< scan sample time, seconds since drive start
  int64_t stamp_ns = 0;       ///< scan sample time on the host clock [ns]
  Pose3 T_odom_lidar;         ///< reported pose
  Pose3 T_odom_lidar_true;    ///< the true pose in the same (odometry) frame
  double latency_s = 0.0;     ///< publication delay after the sample time [s]
  bool outlier = false;       ///< a registration jump happened at this scan
  bool degraded = false;      ///< inside a degradation interval (not dropout: those are absent)
};

class LidarOdometryModel {
 public:
  /// `noise` false: only the degradations apply (the chain then reproduces the truth exactly).
  LidarOdometryModel(const Drive& drive, const Pose3& T_imu_lidar, double rate_hz,
                     const LidarOdometryParams& params, uint64_t seed, bool noise = true);
  /// All published samples in time order (dropouts leave gaps).
  std::vector<LidarOdometrySample> Generate() const;
  /// T_world_odom: the odometry frame in the world.
  Pose3 T_world_odom() const;

 private:
  Drive drive_;
  Pose3 T_imu_lidar_;
  double rate_hz_;
  LidarOdometryParams params_;
  uint64_t seed_;
  bool noise_;
};

}  // namespace roamer::sim
