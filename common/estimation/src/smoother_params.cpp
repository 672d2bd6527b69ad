#include "roamer/estimation/smoother_params.h"

#include <cmath>
#include <string>

namespace roamer::estimation {

namespace {
Status Bad(const std::string& key, const std::string& why) { return Status::Error(key + ": " + why); }
}  // namespace

const char* ToString(FusionMode m) { return EnumName(m); }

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

const char* ToString(NodePolicy p) { return EnumName(p); }
const char* ToString(RadarFactorType t) { return EnumName(t); }
const char* ToString(LinearSolver s) { return EnumName(s); }

// Upper bounds: far beyond any sensible setting, tight enough that a slip of the finger (a σ in
// mm typed as m, a period in ms typed as s) is an error at start-up instead of a drifting estimate.
constexpr double kPi = 3.14159265358979;

const ParamTable<InMotionInitParams>& InMotionInitParamTable() {
  using P = InMotionInitParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, enabled, "enabled", "", Range::Any(), "initialise from radar while moving (modes that fuse radar)"),
      ROAMER_PARAM(P, window_s, "window_s", "s", Range::OpenClosed(0, 5), "beams and IMU samples used (a sweep is ~0.3 s)"),
      ROAMER_PARAM(P, delay_s, "delay_s", "s", Range::Closed(0, 10), "IMU time before trying, so a restarted service's state backup wins"),
      ROAMER_PARAM(P, min_beams, "min_beams", "", Range::Closed(6, 100000), "valid beams in the window (6 unknowns)"),
      ROAMER_PARAM(P, min_azimuth_span_rad, "min_azimuth_span_rad", "rad", Range::Closed(0, 2 * kPi), "azimuth spread of those beams (lateral observability)"),
      ROAMER_PARAM(P, min_speed_mps, "min_speed_mps", "m/s", Range::OpenClosed(0, 100), "slower: wait (a standstill initialises statically)"),
      ROAMER_PARAM(P, max_residual_rms_mps, "max_residual_rms_mps", "m/s", Range::OpenClosed(0, 10), "radial-speed fit residual RMS allowed"),
      ROAMER_PARAM(P, gravity_mps2, "gravity_mps2", "m/s^2", Range::Open(9, 10.6), "gravity magnitude used (not measurable while moving)"),
      ROAMER_PARAM(P, tilt_sigma_rad, "tilt_sigma_rad", "rad", Range::OpenClosed(0, kPi), "prior sigma of roll/pitch"),
      ROAMER_PARAM(P, velocity_sigma_mps, "velocity_sigma_mps", "m/s", Range::OpenClosed(0, 100), "floor of the velocity prior sigma per axis"),
      ROAMER_PARAM(P, gyro_bias_sigma_radps, "gyro_bias_sigma_radps", "rad/s", Range::OpenClosed(0, 1), "gyro bias prior sigma around 0"),
  };
  return t;
}

const ParamTable<InitializerParams>& InitializerParamTable() {
  using P = InitializerParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM(P, duration_s, "duration_s", "s", Range::OpenClosed(0, 10), "rest segment used for the static estimate"),
        ROAMER_PARAM(P, max_accel_std_mps2, "max_accel_std_mps2", "m/s^2", Range::OpenClosed(0, 10), "per-axis std of specific force allowed at rest"),
        ROAMER_PARAM(P, max_gyro_std_radps, "max_gyro_std_radps", "rad/s", Range::OpenClosed(0, 1), "per-axis std of angular rate allowed at rest"),
        ROAMER_PARAM(P, max_gyro_mean_radps, "max_gyro_mean_radps", "rad/s", Range::OpenClosed(0, 1), "a larger mean rate is motion, not bias"),
        ROAMER_PARAM(P, min_gravity_mps2, "min_gravity_mps2", "m/s^2", Range::OpenClosed(0, 20), "plausible |mean specific force| at rest: lower end"),
        ROAMER_PARAM(P, max_gravity_mps2, "max_gravity_mps2", "m/s^2", Range::OpenClosed(0, 20), "upper end (> min_gravity_mps2)"),
    };
    AppendNested(&rows, InMotionInitParamTable(), "in_motion.", "in_motion.", [](P& p) -> InMotionInitParams& { return p.in_motion; });
    return rows;
  }();
  return t;
}

const ParamTable<StandstillParams>& StandstillParamTable() {
  using P = StandstillParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, enabled, "enabled", "", Range::Any(), "detect standstill and add zero-velocity / zero-motion factors"),
      ROAMER_PARAM(P, window_s, "window_s", "s", Range::OpenClosed(0, 10), "IMU window evaluated at each node"),
      ROAMER_PARAM(P, max_accel_std_mps2, "max_accel_std_mps2", "m/s^2", Range::OpenClosed(0, 10), "per-axis std of specific force"),
      ROAMER_PARAM(P, max_gyro_std_radps, "max_gyro_std_radps", "rad/s", Range::OpenClosed(0, 1), "per-axis std of angular rate"),
      ROAMER_PARAM(P, max_radar_speed_mps, "max_radar_speed_mps", "m/s", Range::OpenClosed(0, 10), "|radial speed| of every valid beam in the window"),
      ROAMER_PARAM(P, radar_window_s, "radar_window_s", "s", Range::OpenClosed(0, 10), "radar beams considered"),
      ROAMER_PARAM(P, zero_velocity_sigma_mps, "zero_velocity_sigma_mps", "m/s", Range::OpenClosed(0, 1), "zero-velocity factor sigma"),
      ROAMER_PARAM(P, zero_motion_sigma_rad, "zero_motion_sigma_rad", "rad", Range::OpenClosed(0, 1), "no-rotation between standstill nodes"),
      ROAMER_PARAM(P, zero_motion_sigma_m, "zero_motion_sigma_m", "m", Range::OpenClosed(0, 1), "no-translation between standstill nodes"),
  };
  return t;
}

const ParamTable<DegradationParams>& DegradationParamTable() {
  using P = DegradationParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, enabled, "enabled", "", Range::Any(), "degrade on purpose when behind (the service: on; library and offline runner: off)"),
      ROAMER_PARAM(P, solve_budget_s, "solve_budget_s", "s", Range::Closed(0, 10), "a solve longer than this is overload (wall clock; 0: not used, keeps replays exact)"),
      ROAMER_PARAM(P, max_backlog, "max_backlog", "", Range::Closed(1, 1000000), "more input events waiting than this is overload"),
      ROAMER_PARAM(P, max_behind_s, "max_behind_s", "s", Range::OpenClosed(0, 10), "the oldest waiting input older than this is overload"),
      ROAMER_PARAM(P, raise_after_s, "raise_after_s", "s", Range::Closed(0, 60), "overloaded this long at a level: next level (IMU time)"),
      ROAMER_PARAM(P, lower_after_s, "lower_after_s", "s", Range::OpenClosed(0, 600), "caught up this long: one level down (IMU time)"),
      ROAMER_PARAM(P, reduced_iterations, "reduced_iterations", "", Range::Closed(1, 100), "Ceres iteration cap from level 1 on (<= max_iterations)"),
      ROAMER_PARAM(P, solve_every_nodes, "solve_every_nodes", "", Range::Closed(2, 10), "from level 2 on: a solve every this many new nodes"),
      ROAMER_PARAM(P, radar_keep_one_in, "radar_keep_one_in", "", Range::Closed(2, 100), "level 3: one valid beam in this many is used"),
  };
  return t;
}

const ParamTable<CalibrationParams>& CalibrationParamTable() {
  using P = CalibrationParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, radar_time_offset, "radar_time_offset", "", Range::Any(), "estimate the radar time offset (a beam stamped t was taken at t - offset)"),
      ROAMER_PARAM(P, lidar_time_offset, "lidar_time_offset", "", Range::Any(), "estimate the LiDAR odometry time offset (a pose stamped t was taken at t - offset)"),
      ROAMER_PARAM(P, radar_rotation, "radar_rotation", "", Range::Any(), "estimate a small-angle correction of R_imu_radar (R_nominal Exp(dphi))"),
      ROAMER_PARAM(P, radar_rotation_roll_pitch, "radar_rotation_roll_pitch", "", Range::Any(), "also estimate roll and pitch of the correction (else held at the prior)"),
      ROAMER_PARAM(P, prior_sigma_radar_time_offset_s, "prior_sigma_radar_time_offset_s", "s", Range::OpenClosed(0, 1), "prior sigma of the radar time offset around 0 (the nominal calibration)"),
      ROAMER_PARAM(P, prior_sigma_radar_rotation_rad, "prior_sigma_radar_rotation_rad", "rad", Range::OpenClosed(0, 0.5), "prior sigma per axis of the mounting correction around 0"),
      ROAMER_PARAM(P, prior_sigma_lidar_time_offset_s, "prior_sigma_lidar_time_offset_s", "s", Range::OpenClosed(0, 1), "prior sigma of the LiDAR time offset around 0"),
      ROAMER_PARAM(P, radar_time_offset_random_walk_s_per_sqrt_s, "radar_time_offset_random_walk_s_per_sqrt_s", "s/sqrt(s)", Range::Closed(0, 0.01), "random walk of the radar time offset: its variance in the marginalisation prior grows by q^2 per second of window motion (0: a constant)"),
      ROAMER_PARAM(P, radar_rotation_random_walk_rad_per_sqrt_s, "radar_rotation_random_walk_rad_per_sqrt_s", "rad/sqrt(s)", Range::Closed(0, 0.01), "random walk per estimated axis of the mounting correction (0: a constant)"),
      ROAMER_PARAM(P, lidar_time_offset_random_walk_s_per_sqrt_s, "lidar_time_offset_random_walk_s_per_sqrt_s", "s/sqrt(s)", Range::Closed(0, 0.01), "random walk of the LiDAR time offset (0: a constant)"),
      ROAMER_PARAM(P, min_accel_mps2, "min_accel_mps2", "m/s^2", Range::Closed(0, 50), "window max of dv/dt between nodes below which the time offsets are held"),
      ROAMER_PARAM(P, min_yaw_rate_radps, "min_yaw_rate_radps", "rad/s", Range::Closed(0, 10), "RI: window max yaw rate below which the mounting yaw is held (LRI: min_speed_mps)"),
      ROAMER_PARAM(P, min_speed_mps, "min_speed_mps", "m/s", Range::Closed(0, 100), "window min speed below which the mounting roll and pitch are held, and in LRI its yaw"),
  };
  return t;
}

const ParamTable<SmootherParams>& SmootherParamTable() {
  using P = SmootherParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM(P, mode, "mode", "", Range::Any(), "factors fused: LiDAR+IMU, radar+IMU or all three"),
        ROAMER_PARAM(P, radar_factor, "radar_factor", "", Range::Any(), "forward velocity (the paper's) or full radial speed"),
        ROAMER_PARAM(P, node_policy, "node_policy", "", Range::Any(), "a node every node_period_s (+ LiDAR times), or one per IMU sample"),
        ROAMER_PARAM(P, node_period_s, "node_period_s", "s", Range::OpenClosed(0, 1), "grid node spacing"),
        ROAMER_PARAM(P, min_node_gap_s, "min_node_gap_s", "s", Range::Closed(0, 0.5), "a LiDAR node this close to a free grid node replaces it (<= node_period_s / 2)"),
        ROAMER_PARAM(P, solve_period_s, "solve_period_s", "s", Range::OpenClosed(0, 10), "optimise at most this often (per-IMU policy)"),
        // The window's cost grows with lag_s / node_period_s nodes (plus one per LiDAR scan): beyond
        // kMaxLagS no solve fits the real-time budget, and the lag is a smoother's, not a map's.
        ROAMER_PARAM(P, lag_s, "lag_s", "s", Range::OpenClosed(0, kMaxLagS), "fixed lag: older nodes are marginalised (>= 2 node periods)"),
        ROAMER_PARAM(P, max_iterations, "max_iterations", "", Range::Closed(1, 100), "solver iteration cap per solve (deterministic: no wall-clock limit)"),
        ROAMER_PARAM(P, initial_trust_region_radius, "initial_trust_region_radius", "", Range::Closed(1, 1e16), "Levenberg-Marquardt initial radius (near Gauss-Newton)"),
        ROAMER_PARAM(P, accel_noise_scale, "accel_noise_scale", "", Range::OpenClosed(0, 1000), "multiplies the accelerometer noise density of vehicle.yaml"),
        ROAMER_PARAM(P, gyro_noise_scale, "gyro_noise_scale", "", Range::OpenClosed(0, 1000), "multiplies the gyroscope noise density"),
        ROAMER_PARAM(P, imu_bias_walk_scale, "imu_bias_walk_scale", "", Range::OpenClosed(0, 1000), "multiplies gyro and accel bias random walks"),
        ROAMER_PARAM(P, linear_solver, "linear_solver", "", Range::Any(), "block_elimination: the window's own LM (block Cholesky in time order); the others: Ceres, a fresh problem per solve"),
        ROAMER_PARAM(P, compute_covariance, "compute_covariance", "", Range::Any(), "covariance of the newest node after each solve"),
        ROAMER_PARAM(P, relinearize_threshold, "relinearize_threshold", "rad, m, m/s", Range::Closed(0, 1), "block_elimination: a term whose nodes moved less than this per tangent component since its last evaluation uses its linear model (0: off)"),
        ROAMER_PARAM(P, lidar_huber_scale, "lidar_huber_scale", "sigma", Range::OpenClosed(0, 100), "Huber threshold on the whitened 6-d LiDAR residual norm"),
        ROAMER_PARAM(P, radar_huber_scale, "radar_huber_scale", "sigma", Range::OpenClosed(0, 100), "Huber threshold on the whitened radar residual"),
        ROAMER_PARAM(P, radar_sigma_mps, "radar_sigma_mps", "m/s", Range::OpenClosed(0, 10), "radar speed noise"),
        ROAMER_PARAM(P, lidar_cov_scale, "lidar_cov_scale", "", Range::OpenClosed(0, 1e6), "multiplies the covariance the odometry reports"),
        ROAMER_PARAM(P, radar_max_abs_speed_mps, "radar_max_abs_speed_mps", "m/s", Range::OpenClosed(0, 300), "beams reading more are rejected as implausible"),
        ROAMER_PARAM(P, prior_roll_pitch_sigma_rad, "prior.roll_pitch_sigma_rad", "rad", Range::OpenClosed(0, kPi), "initial prior on roll and pitch"),
        ROAMER_PARAM(P, prior_yaw_sigma_rad, "prior.yaw_sigma_rad", "rad", Range::OpenClosed(0, kPi), "yaw is unobservable: fixes the gauge"),
        ROAMER_PARAM(P, prior_position_sigma_m, "prior.position_sigma_m", "m", Range::OpenClosed(0, 1000), "position gauge"),
        ROAMER_PARAM(P, prior_velocity_sigma_mps, "prior.velocity_sigma_mps", "m/s", Range::OpenClosed(0, 100), "at rest after static initialisation"),
        ROAMER_PARAM(P, prior_accel_bias_sigma_mps2, "prior.accel_bias_sigma_mps2", "m/s^2", Range::OpenClosed(0, 10), "accel bias is unobservable at rest"),
        ROAMER_PARAM(P, prior_gyro_bias_sigma_radps, "prior.gyro_bias_sigma_radps", "rad/s", Range::OpenClosed(0, 1), "after averaging the rest segment"),
        ROAMER_PARAM(P, restart_covariance_inflation, "restart_covariance_inflation", "", Range::Closed(1, 1e6), "multiplies a restart prior's covariance"),
        ROAMER_PARAM(P, repropagate_accel_bias_mps2, "repropagate.accel_bias_mps2", "m/s^2", Range::OpenClosed(0, 10), "re-integrate the preintegration when the accel bias moved further"),
        ROAMER_PARAM(P, repropagate_gyro_bias_radps, "repropagate.gyro_bias_radps", "rad/s", Range::OpenClosed(0, 1), "same for the gyro bias"),
    };
    AppendNested(&rows, InitializerParamTable(), "init.", "init.", [](P& p) -> InitializerParams& { return p.init; });
    AppendNested(&rows, StandstillParamTable(), "standstill.", "standstill.", [](P& p) -> StandstillParams& { return p.standstill; });
    AppendNested(&rows, DegradationParamTable(), "degradation.", "degradation.", [](P& p) -> DegradationParams& { return p.degradation; });
    AppendNested(&rows, CalibrationParamTable(), "calibration.", "calibration.", [](P& p) -> CalibrationParams& { return p.calibration; });
    return rows;
  }();
  return t;
}

// Validate: every row's range (CheckRanges), then the relations between rows, named by key.
Status InMotionInitParams::Validate() const { return CheckRanges(InMotionInitParamTable(), *this); }

Status InitializerParams::Validate() const {
  if (Status s = CheckRanges(InitializerParamTable(), *this); !s) return s;
  if (!(max_gravity_mps2 > min_gravity_mps2)) {
    return Bad("min_gravity_mps2", "need 0 < min_gravity_mps2 < max_gravity_mps2");
  }
  return Status::Ok();
}

Status StandstillParams::Validate() const { return CheckRanges(StandstillParamTable(), *this); }

Status SmootherParams::Validate() const {
  if (Status s = CheckRanges(SmootherParamTable(), *this); !s) return s;
  if (min_node_gap_s > 0.5 * node_period_s) return Bad("min_node_gap_s", "must be in [0, node_period_s / 2]");
  if (lag_s < 2.0 * node_period_s) return Bad("lag_s", "must be >= 2 node periods");
  if (Status s = init.Validate(); !s) return Status::Error("init." + s.reason);
  if (Status s = degradation.Validate(); !s) return Status::Error("degradation." + s.reason);
  if (degradation.reduced_iterations > max_iterations)
    return Bad("degradation.reduced_iterations", "must be <= max_iterations");
  return Status::Ok();
}

}  // namespace roamer::estimation
