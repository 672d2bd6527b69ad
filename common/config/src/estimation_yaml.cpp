#include "roamer/config/estimation_yaml.h"

#include <string>

namespace roamer::config {

using estimation::FusionMode;
using estimation::LinearSolver;
using estimation::NodePolicy;
using estimation::RadarFactorType;
using estimation::SmootherParams;

namespace {

template <typename E>
E ParseEnum(const ParamReader& r, const std::string& key, E current,
            std::initializer_list<std::pair<const char*, E>> options) {
  if (!r.Has(key)) {
    std::string value = "?";
    for (const auto& [name, v] : options) {
      if (v == current) value = name;
    }
    r.GetOr(key, &value);  // records the default in the effective values
    return current;
  }
  std::string value;
  r.Get(key, &value);
  std::string allowed;
  for (const auto& [name, v] : options) {
    if (value == name) return v;
    allowed += (allowed.empty() ? "" : ", ") + std::string(name);
  }
  r.Fail(key, "expected one of " + allowed + ", got '" + value + "'");
}

}  // namespace

SmootherParams LoadSmoother(const ParamReader& r) {
  SmootherParams p;
  p.mode = ParseEnum(r, "mode", p.mode,
                     {{"LI", FusionMode::kLI}, {"RI", FusionMode::kRI}, {"LRI", FusionMode::kLRI}});
  p.radar_factor = ParseEnum(r, "radar_factor", p.radar_factor,
                             {{"forward", RadarFactorType::kForward}, {"radial", RadarFactorType::kRadial}});
  p.node_policy = ParseEnum(r, "node_policy", p.node_policy,
                            {{"grid", NodePolicy::kGrid}, {"per_imu", NodePolicy::kPerImu}});
  r.GetOr("node_period_s", &p.node_period_s);
  r.GetOr("min_node_gap_s", &p.min_node_gap_s);
  r.GetOr("solve_period_s", &p.solve_period_s);
  r.GetOr("lag_s", &p.lag_s);
  r.GetOr("max_iterations", &p.max_iterations);
  r.GetOr("initial_trust_region_radius", &p.initial_trust_region_radius);
  r.GetOr("accel_noise_scale", &p.accel_noise_scale);
  r.GetOr("gyro_noise_scale", &p.gyro_noise_scale);
  r.GetOr("imu_bias_walk_scale", &p.imu_bias_walk_scale);
  p.linear_solver = ParseEnum(r, "linear_solver", p.linear_solver,
                              {{"dense_schur", LinearSolver::kDenseSchur},
                               {"sparse_normal_cholesky", LinearSolver::kSparseNormalCholesky},
                               {"dense_qr", LinearSolver::kDenseQr}});
  r.GetOr("compute_covariance", &p.compute_covariance);
  r.GetOr("lidar_huber_scale", &p.lidar_huber_scale);
  r.GetOr("radar_huber_scale", &p.radar_huber_scale);
  r.GetOr("radar_sigma_mps", &p.radar_sigma_mps);
  r.GetOr("lidar_cov_scale", &p.lidar_cov_scale);
  r.GetOr("radar_max_abs_speed_mps", &p.radar_max_abs_speed_mps);
  r.GetOr("prior.roll_pitch_sigma_rad", &p.prior_roll_pitch_sigma_rad);
  r.GetOr("prior.yaw_sigma_rad", &p.prior_yaw_sigma_rad);
  r.GetOr("prior.position_sigma_m", &p.prior_position_sigma_m);
  r.GetOr("prior.velocity_sigma_mps", &p.prior_velocity_sigma_mps);
  r.GetOr("prior.accel_bias_sigma_mps2", &p.prior_accel_bias_sigma_mps2);
  r.GetOr("prior.gyro_bias_sigma_radps", &p.prior_gyro_bias_sigma_radps);
  r.GetOr("restart_covariance_inflation", &p.restart_covariance_inflation);
  r.GetOr("repropagate.accel_bias_mps2", &p.repropagate_accel_bias_mps2);
  r.GetOr("repropagate.gyro_bias_radps", &p.repropagate_gyro_bias_radps);
  r.GetOr("init.duration_s", &p.init.duration_s);
  r.GetOr("init.max_accel_std_mps2", &p.init.max_accel_std_mps2);
  r.GetOr("init.max_gyro_std_radps", &p.init.max_gyro_std_radps);
  r.GetOr("init.max_gyro_mean_radps", &p.init.max_gyro_mean_radps);
  r.GetOr("init.min_gravity_mps2", &p.init.min_gravity_mps2);
  r.GetOr("init.max_gravity_mps2", &p.init.max_gravity_mps2);
  r.GetOr("init.in_motion.enabled", &p.init.in_motion.enabled);
  r.GetOr("init.in_motion.window_s", &p.init.in_motion.window_s);
  r.GetOr("init.in_motion.delay_s", &p.init.in_motion.delay_s);
  r.GetOr("init.in_motion.min_beams", &p.init.in_motion.min_beams);
  r.GetOr("init.in_motion.min_azimuth_span_rad", &p.init.in_motion.min_azimuth_span_rad);
  r.GetOr("init.in_motion.min_speed_mps", &p.init.in_motion.min_speed_mps);
  r.GetOr("init.in_motion.max_residual_rms_mps", &p.init.in_motion.max_residual_rms_mps);
  r.GetOr("init.in_motion.gravity_mps2", &p.init.in_motion.gravity_mps2);
  r.GetOr("init.in_motion.tilt_sigma_rad", &p.init.in_motion.tilt_sigma_rad);
  r.GetOr("init.in_motion.velocity_sigma_mps", &p.init.in_motion.velocity_sigma_mps);
  r.GetOr("init.in_motion.gyro_bias_sigma_radps", &p.init.in_motion.gyro_bias_sigma_radps);
  r.GetOr("standstill.enabled", &p.standstill.enabled);
  r.GetOr("standstill.window_s", &p.standstill.window_s);
  r.GetOr("standstill.max_accel_std_mps2", &p.standstill.max_accel_std_mps2);
  r.GetOr("standstill.max_gyro_std_radps", &p.standstill.max_gyro_std_radps);
  r.GetOr("standstill.max_radar_speed_mps", &p.standstill.max_radar_speed_mps);
  r.GetOr("standstill.radar_window_s", &p.standstill.radar_window_s);
  r.GetOr("standstill.zero_velocity_sigma_mps", &p.standstill.zero_velocity_sigma_mps);
  r.GetOr("standstill.zero_motion_sigma_rad", &p.standstill.zero_motion_sigma_rad);
  r.GetOr("standstill.zero_motion_sigma_m", &p.standstill.zero_motion_sigma_m);
  r.GetOr("degradation.enabled", &p.degradation.enabled);
  r.GetOr("degradation.solve_budget_s", &p.degradation.solve_budget_s);
  r.GetOr("degradation.max_backlog", &p.degradation.max_backlog);
  r.GetOr("degradation.max_behind_s", &p.degradation.max_behind_s);
  r.GetOr("degradation.raise_after_s", &p.degradation.raise_after_s);
  r.GetOr("degradation.lower_after_s", &p.degradation.lower_after_s);
  r.GetOr("degradation.reduced_iterations", &p.degradation.reduced_iterations);
  r.GetOr("degradation.solve_every_nodes", &p.degradation.solve_every_nodes);
  r.GetOr("degradation.radar_keep_one_in", &p.degradation.radar_keep_one_in);
  if (Status s = p.Validate(); !s) {
    // The reason starts with the (dotted) key; map the prior./repropagate. names back.
    const std::string key = s.reason.substr(0, s.reason.find(':'));
    r.Fail(key, s.reason);
  }
  return p;
}

}  // namespace roamer::config
