#include "roamer/estimation/smoother_params.h"

#include <cmath>
#include <string>

namespace roamer::estimation {

namespace {
bool Pos(double v) { return std::isfinite(v) && v > 0.0; }
Status Bad(const std::string& key, const std::string& why) { return Status::Error(key + ": " + why); }
}  // namespace

const char* ToString(FusionMode m) {
  switch (m) {
    case FusionMode::kLI: return "LI";
    case FusionMode::kRI: return "RI";
    case FusionMode::kLRI: return "LRI";
  }
  return "?";
}

const char* ToString(OutputMode m) {
  switch (m) {
    case OutputMode::kInitialising: return "initialising";
    case OutputMode::kImuOnly: return "IMU";
    case OutputMode::kLI: return "LI";
    case OutputMode::kRI: return "RI";
    case OutputMode::kLRI: return "LRI";
  }
  return "?";
}

const char* ToString(NodePolicy p) { return p == NodePolicy::kGrid ? "grid" : "per_imu"; }
const char* ToString(RadarFactorType t) { return t == RadarFactorType::kForward ? "forward" : "radial"; }
const char* ToString(LinearSolver s) {
  switch (s) {
    case LinearSolver::kDenseSchur: return "dense_schur";
    case LinearSolver::kSparseNormalCholesky: return "sparse_normal_cholesky";
    case LinearSolver::kDenseQr: return "dense_qr";
  }
  return "?";
}

Status InitializerParams::Validate() const {
  if (!Pos(duration_s) || duration_s > 10.0) return Bad("duration_s", "must be in (0, 10]");
  if (!Pos(max_accel_std_mps2)) return Bad("max_accel_std_mps2", "must be > 0");
  if (!Pos(max_gyro_std_radps)) return Bad("max_gyro_std_radps", "must be > 0");
  if (!Pos(max_gyro_mean_radps)) return Bad("max_gyro_mean_radps", "must be > 0");
  if (!Pos(min_gravity_mps2) || !(max_gravity_mps2 > min_gravity_mps2)) {
    return Bad("min_gravity_mps2", "need 0 < min_gravity_mps2 < max_gravity_mps2");
  }
  if (auto s = in_motion.Validate(); !s) return Status::Error("in_motion." + s.reason);
  return Status::Ok();
}

Status InMotionInitParams::Validate() const {
  if (!Pos(window_s) || window_s > 5.0) return Bad("window_s", "must be in (0, 5]");
  if (!(delay_s >= 0.0 && delay_s <= 10.0)) return Bad("delay_s", "must be in [0, 10]");
  if (min_beams < 6) return Bad("min_beams", "must be >= 6 (6 unknowns)");
  if (!(min_azimuth_span_rad >= 0.0)) return Bad("min_azimuth_span_rad", "must be >= 0");
  if (!Pos(min_speed_mps)) return Bad("min_speed_mps", "must be > 0");
  if (!Pos(max_residual_rms_mps)) return Bad("max_residual_rms_mps", "must be > 0");
  if (!(gravity_mps2 > 9.0 && gravity_mps2 < 10.6)) return Bad("gravity_mps2", "must be in (9, 10.6)");
  if (!Pos(tilt_sigma_rad)) return Bad("tilt_sigma_rad", "must be > 0");
  if (!Pos(velocity_sigma_mps)) return Bad("velocity_sigma_mps", "must be > 0");
  if (!Pos(gyro_bias_sigma_radps)) return Bad("gyro_bias_sigma_radps", "must be > 0");
  return Status::Ok();
}

Status StandstillParams::Validate() const {
  if (!Pos(window_s)) return Bad("window_s", "must be > 0");
  if (!Pos(max_accel_std_mps2)) return Bad("max_accel_std_mps2", "must be > 0");
  if (!Pos(max_gyro_std_radps)) return Bad("max_gyro_std_radps", "must be > 0");
  if (!Pos(max_radar_speed_mps)) return Bad("max_radar_speed_mps", "must be > 0");
  if (!Pos(radar_window_s)) return Bad("radar_window_s", "must be > 0");
  if (!Pos(zero_velocity_sigma_mps)) return Bad("zero_velocity_sigma_mps", "must be > 0");
  if (!Pos(zero_motion_sigma_rad)) return Bad("zero_motion_sigma_rad", "must be > 0");
  if (!Pos(zero_motion_sigma_m)) return Bad("zero_motion_sigma_m", "must be > 0");
  return Status::Ok();
}

Status SmootherParams::Validate() const {
  if (!Pos(node_period_s) || node_period_s > 1.0) return Bad("node_period_s", "must be in (0, 1]");
  if (!(min_node_gap_s >= 0.0) || min_node_gap_s > 0.5 * node_period_s) {
    return Bad("min_node_gap_s", "must be in [0, node_period_s / 2]");
  }
  if (!Pos(solve_period_s) || solve_period_s > 10.0) return Bad("solve_period_s", "must be in (0, 10]");
  if (!Pos(lag_s) || lag_s < 2.0 * node_period_s) return Bad("lag_s", "must be >= 2 node periods");
  // The window's cost grows with lag_s / node_period_s nodes (plus one per LiDAR scan): beyond
  // kMaxLagS no solve fits the real-time budget, and the lag is a smoother's, not a map's.
  if (lag_s > kMaxLagS) return Bad("lag_s", "must be <= " + std::to_string(static_cast<int>(kMaxLagS)) + " s");
  if (!(initial_trust_region_radius >= 1.0 && initial_trust_region_radius <= 1e16))
    return Bad("initial_trust_region_radius", "must be in [1, 1e16]");
  if (!(accel_noise_scale > 0.0 && accel_noise_scale <= 1000.0)) return Bad("accel_noise_scale", "must be in (0, 1000]");
  if (!(gyro_noise_scale > 0.0 && gyro_noise_scale <= 1000.0)) return Bad("gyro_noise_scale", "must be in (0, 1000]");
  if (!(imu_bias_walk_scale > 0.0 && imu_bias_walk_scale <= 1000.0))
    return Bad("imu_bias_walk_scale", "must be in (0, 1000]");
  if (max_iterations < 1 || max_iterations > 100) return Bad("max_iterations", "must be in [1, 100]");
  if (!Pos(lidar_huber_scale)) return Bad("lidar_huber_scale", "must be > 0");
  if (!Pos(radar_huber_scale)) return Bad("radar_huber_scale", "must be > 0");
  if (!Pos(radar_sigma_mps)) return Bad("radar_sigma_mps", "must be > 0");
  if (!Pos(lidar_cov_scale)) return Bad("lidar_cov_scale", "must be > 0");
  if (!Pos(radar_max_abs_speed_mps)) return Bad("radar_max_abs_speed_mps", "must be > 0");
  if (!Pos(prior_roll_pitch_sigma_rad)) return Bad("prior.roll_pitch_sigma_rad", "must be > 0");
  if (!Pos(prior_yaw_sigma_rad)) return Bad("prior.yaw_sigma_rad", "must be > 0");
  if (!Pos(prior_position_sigma_m)) return Bad("prior.position_sigma_m", "must be > 0");
  if (!Pos(prior_velocity_sigma_mps)) return Bad("prior.velocity_sigma_mps", "must be > 0");
  if (!Pos(prior_accel_bias_sigma_mps2)) return Bad("prior.accel_bias_sigma_mps2", "must be > 0");
  if (!Pos(prior_gyro_bias_sigma_radps)) return Bad("prior.gyro_bias_sigma_radps", "must be > 0");
  if (!(restart_covariance_inflation >= 1.0)) {
    return Bad("restart_covariance_inflation", "must be >= 1");
  }
  if (!Pos(repropagate_accel_bias_mps2)) return Bad("repropagate.accel_bias_mps2", "must be > 0");
  if (!Pos(repropagate_gyro_bias_radps)) return Bad("repropagate.gyro_bias_radps", "must be > 0");
  if (Status s = init.Validate(); !s) return Status::Error("init." + s.reason);
  if (Status s = standstill.Validate(); !s) return Status::Error("standstill." + s.reason);
  if (Status s = degradation.Validate(); !s) return Status::Error("degradation." + s.reason);
  if (degradation.reduced_iterations > max_iterations)
    return Bad("degradation.reduced_iterations", "must be <= max_iterations");
  return Status::Ok();
}

}  // namespace roamer::estimation
