#pragma once
// Parameters of the fixed-lag smoother and its helpers (in-class defaults = config/fusion_smoother.yaml).
// Each key, unit, range and description is stated once, in the tables of smoother_params.cpp
// (SmootherParamTable); roamer/config/estimation_yaml.h fills the struct from YAML through them.
#include <cstdint>
#include <string>
#include <utility>

#include "roamer/core/param_table.h"
#include "roamer/core/status.h"
#include "roamer/estimation/degradation.h"
#include "roamer/estimation/estimator_state.h"

namespace roamer::estimation {

/// In-motion initialisation from radar without any prior state (a smoother restarted with no state
/// backup while the vehicle moves). See InMotionInitializer.
struct InMotionInitParams {
  bool enabled = true;                  ///< only in modes that fuse radar
  double window_s = 0.6;                ///< beams and IMU samples used [s] (a sweep is ~0.3 s)
  /// No in-motion initialisation before this much IMU time since the first sample: a restarted
  /// service's state backup (discovered a little after the sensor topics) must win over a new
  /// frame. In the core, not the service, so that an input-log replay gives the same estimate.
  double delay_s = 1.0;
  int min_beams = 20;                   ///< valid beams in the window
  double min_azimuth_span_rad = 0.35;   ///< azimuth spread of those beams (lateral observability) [rad]
  double min_speed_mps = 1.5;           ///< slower: wait (a standstill initialises statically) [m/s]
  double max_residual_rms_mps = 0.25;   ///< radial-speed fit residual RMS allowed [m/s]
  double gravity_mps2 = 9.80665;        ///< gravity magnitude used (not measurable while moving) [m/s²]
  double tilt_sigma_rad = 0.03;         ///< prior σ of roll/pitch [rad]
  double velocity_sigma_mps = 0.15;     ///< floor of the velocity prior σ per axis [m/s]
  double gyro_bias_sigma_radps = 0.005; ///< gyro bias unknown: prior σ around 0 [rad/s]
  Status Validate() const;
};

/// Static initialisation from a rest segment (paper, "Initialization").
struct InitializerParams {
  double duration_s = 1.0;              ///< rest segment length used for the estimate [s]
  double max_accel_std_mps2 = 0.08;     ///< per-axis std of specific force allowed at rest [m/s²]
  double max_gyro_std_radps = 0.01;     ///< per-axis std of angular rate allowed at rest [rad/s]
  double max_gyro_mean_radps = 0.05;    ///< a larger mean rate is motion, not bias [rad/s]
  double min_gravity_mps2 = 9.0;        ///< plausible range of |mean specific force| [m/s²]
  double max_gravity_mps2 = 10.6;
  InMotionInitParams in_motion;
  Status Validate() const;
};

/// Standstill detection: IMU variance low AND (when radar is fused) radar reading ~zero.
struct StandstillParams {
  bool enabled = true;
  double window_s = 0.3;                ///< IMU window evaluated at each node [s]
  double max_accel_std_mps2 = 0.05;     ///< per-axis std of specific force [m/s²]
  double max_gyro_std_radps = 0.008;    ///< per-axis std of angular rate [rad/s]
  double max_radar_speed_mps = 0.12;    ///< |radial speed| of every valid beam in the window [m/s]
  double radar_window_s = 0.3;          ///< radar beams considered [s]
  double zero_velocity_sigma_mps = 0.005;     ///< zero-velocity factor sigma [m/s]
  double zero_motion_sigma_rad = 1e-4;        ///< no-rotation between standstill nodes [rad]
  double zero_motion_sigma_m = 1e-3;          ///< no-translation between standstill nodes [m]
  Status Validate() const;
};

enum class NodePolicy : uint8_t {
  kGrid = 0,       ///< a node every node_period_s plus one at each LiDAR scan time
  kPerImu = 1,     ///< the paper's node per IMU sample (LiDAR snapped to the nearest sample)
};
enum class RadarFactorType : uint8_t {
  kForward = 0,    ///< the paper's forward-velocity factor (v_fwd = −v_d / cos az)
  kRadial = 1,     ///< full radial speed along the beam bearing
};
enum class LinearSolver : uint8_t {
  kDenseSchur = 0,            ///< Ceres, a fresh ceres::Problem per solve
  kSparseNormalCholesky = 1,  ///< Ceres
  kDenseQr = 2,               ///< Ceres
  kBlockElimination = 3,      ///< the window's own LM, block Cholesky in time order (smoother/block_solver.h)
};

/// Online calibration of the radar and the LiDAR odometry's time (smoother.calibration.*): extra states of the window, off by
/// default. Convention (roamer/sim/calibration_error.h): a beam stamped t was taken at t − δt;
/// the true R_imu_radar = R_nominal Exp(δφ). Each state starts at 0 (vehicle.yaml) with a prior
/// of the stated σ; it is one block the window keeps, so the marginalisation prior carries what
/// the leaving beams said about it. It is held at its estimate (constant in the solve) while the
/// window lacks the motion that makes it observable: the time offset needs acceleration
/// (δt·v̇ is what it changes), the mounting yaw needs yaw rate (in a turn the IMU's centripetal
/// acceleration tells the velocity's direction in the body frame; on a straight road a yawed
/// radar is indistinguishable from sideslip), roll and pitch need speed.
struct CalibrationParams {
  bool radar_time_offset = false;               ///< estimate δt_radar
  bool lidar_time_offset = false;               ///< estimate δt_lidar (the odometry's poses)
  bool radar_rotation = false;                  ///< estimate δφ_radar (its yaw; roll/pitch see below)
  /// Also free roll and pitch of δφ (else held at the prior). Off: on the miscalibrated drive they
  /// absorbed the unmodelled LiDAR offset and the body's squat/dive (pitch −3.4° for a true 0).
  bool radar_rotation_roll_pitch = false;
  double prior_sigma_radar_time_offset_s = 0.05;  ///< prior σ of δt around 0 [s]
  double prior_sigma_radar_rotation_rad = 0.05;   ///< prior σ per axis of δφ around 0 [rad]
  double prior_sigma_lidar_time_offset_s = 0.05;  ///< prior σ of δt_lidar around 0 [s]
  // Random walks: what the window's marginalisation prior forgets of a block per √s of window
  // motion (its variance grows by q²·Δt), so a drifting value is followed; 0 = a constant.
  double radar_time_offset_random_walk_s_per_sqrt_s = 0.0;  ///< q of δt_radar [s/√s]
  double radar_rotation_random_walk_rad_per_sqrt_s = 0.0;   ///< q per estimated axis of δφ [rad/√s]
  double lidar_time_offset_random_walk_s_per_sqrt_s = 0.0;  ///< q of δt_lidar [s/√s]
  double min_accel_mps2 = 0.5;                  ///< window max |Δv/Δt| between nodes to free δt [m/s²]
  double min_yaw_rate_radps = 0.1;              ///< RI: window max |yaw rate| to free the yaw of δφ [rad/s]
  double min_speed_mps = 1.0;                   ///< window min speed to free roll/pitch of δφ, and its yaw in LRI [m/s]
  bool Any() const { return radar_time_offset || radar_rotation || lidar_time_offset; }
};

/// Upper bound on SmootherParams::lag_s [s] (see Validate).
inline constexpr double kMaxLagS = 30.0;

struct SmootherParams {
  FusionMode mode = FusionMode::kLRI;
  RadarFactorType radar_factor = RadarFactorType::kRadial;
  NodePolicy node_policy = NodePolicy::kGrid;
  double node_period_s = 0.1;           ///< grid node spacing [s]
  double min_node_gap_s = 0.05;         ///< a LiDAR node this close to a free grid node replaces it [s]
  double solve_period_s = 0.1;          ///< optimise at most this often (per-IMU policy) [s]
  double lag_s = 1.5;                   ///< fixed lag: nodes older than newest − lag are marginalised [s], <= kMaxLagS

  // Solver (deterministic: a fixed iteration cap, never a wall-clock limit).
  int max_iterations = 4;
  /// Levenberg-Marquardt initial trust-region radius (Ceres' default is 1e4). The window is warm
  /// started near its optimum but badly conditioned (tight IMU chains, weakly constrained common
  /// modes), and LM's damping diag(JᵀJ)/radius at 1e4 throttles exactly those directions: measured
  /// on default_s1, a solve needed ~20 iterations to converge, so the 4-iteration cap left most of
  /// each correction undone (LI v_fwd RMSE 0.23 m/s; a restarted smoother's biases ran away).
  /// Starting near Gauss-Newton converges in 1-3 iterations (with the gauge anchor, smoother.h).
  double initial_trust_region_radius = 1e10;
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;  ///< Ceres; block_elimination is measured faster (README "Smoother speed")
  bool compute_covariance = true;       ///< covariance of the newest node after each solve
  /// block_elimination only: a term whose nodes all moved less than this in every tangent
  /// component since it was last evaluated (rotation rad, position m, velocity m/s, biases m/s² and
  /// rad/s) adds its linear model about that point instead of being evaluated (iSAM2's fluid
  /// relinearisation, block_solver.h); 0: every moved term is evaluated. Terms whose nodes did not
  /// move at all reuse their linearisation either way (bit for bit the same). 0.01: measured on
  /// default_s1 within 0.5 % of 0's velocity RMSE and RPE10, at about half the CPU per update
  /// (README "Smoother speed"; 0.1 put the lateral RMSE 1.7 % up).
  double relinearize_threshold = 0.01;

  // IMU noise used by the preintegration: the datasheet values of vehicle.yaml times these. The
  // datasheet describes the sensor on a bench; on the vehicle, engine vibration and terrain shocks
  // ring the structure at 18-60 Hz, and over a 0.1 s node interval that integrates to far more than
  // the white noise: a 3 m/s² shock ringing at 30 Hz leaves ~0.016 m/s of velocity, ~80× the
  // datasheet σ_v = 5.9e-4·√0.1; with ~3 shocks/s at 10 m/s the RMS excess is ~45× (accel), ~12×
  // (gyro, 0.03 rad/s per m/s²). With the datasheet values the IMU factors were 10-80σ
  // inconsistent and pulled the window; measured on default_s1 LRI: v_fwd RMSE 0.047 → 0.019 m/s,
  // RPE10 0.120 → 0.040 (scales 30/10/10), flat between 30 and 50.
  double accel_noise_scale = 40.0;      ///< multiplies the accelerometer noise density
  double gyro_noise_scale = 10.0;       ///< multiplies the gyroscope noise density
  double imu_bias_walk_scale = 10.0;    ///< multiplies gyro and accel bias random walks

  // Robust losses (paper, "Implementation Details": Huber on LiDAR and radar).
  /// Huber threshold on the whitened 6-d LiDAR residual NORM [σ]. An inlier's norm is χ with 6
  /// degrees of freedom (mean ≈ √6 ≈ 2.45), so the threshold must scale with the dimension:
  /// 3.55 = √χ²₆(0.95) keeps 95 % of inliers at full weight. A threshold of 1.0 down-weights nearly
  /// every inlier by ~1/|r|; a disturbance then raises all residuals, lowers their weights
  /// further and the LI estimate runs away from the LiDAR (measured, default_s1 LI: v_fwd RMSE
  /// 0.98 m/s).
  double lidar_huber_scale = 3.55;
  double radar_huber_scale = 1.0;       ///< on the whitened scalar residual [σ]
  double radar_sigma_mps = 0.1;         ///< radar speed noise [m/s]
  double lidar_cov_scale = 1.0;         ///< multiplies the covariance the odometry reports
  double radar_max_abs_speed_mps = 40;  ///< beams reading more are rejected as implausible [m/s]

  // Priors at initialisation.
  double prior_roll_pitch_sigma_rad = 0.02;
  double prior_yaw_sigma_rad = 1e-3;    ///< yaw is unobservable: fixes the gauge [rad]
  double prior_position_sigma_m = 1e-3; ///< position gauge [m]
  double prior_velocity_sigma_mps = 0.02;     ///< at rest after static initialisation [m/s]
  double prior_accel_bias_sigma_mps2 = 0.05;  ///< accel bias is unobservable at rest [m/s²]
  double prior_gyro_bias_sigma_radps = 0.002; ///< after averaging the rest segment [rad/s]
  double restart_covariance_inflation = 4.0;  ///< multiplies a restart prior's covariance

  // Preintegration re-linearisation: repropagate when the bias estimate moved further.
  double repropagate_accel_bias_mps2 = 0.02;
  double repropagate_gyro_bias_radps = 0.002;

  InitializerParams init;
  StandstillParams standstill;
  DegradationParams degradation;        ///< degradation.h: off by default (deterministic)
  CalibrationParams calibration;        ///< online calibration states: off by default

  bool UsesLidar() const { return mode != FusionMode::kRI; }
  bool UsesRadar() const { return mode != FusionMode::kLI; }
  Status Validate() const;
};

const char* ToString(NodePolicy p);
const char* ToString(RadarFactorType t);
const char* ToString(LinearSolver s);

/// Every parameter of each struct (key, member, unit, range, doc), keys relative to its map.
const ParamTable<InMotionInitParams>& InMotionInitParamTable();
const ParamTable<InitializerParams>& InitializerParamTable();
const ParamTable<StandstillParams>& StandstillParamTable();
const ParamTable<DegradationParams>& DegradationParamTable();
const ParamTable<CalibrationParams>& CalibrationParamTable();
/// SmootherParams' own rows followed by init.*, standstill.*, degradation.* and calibration.*: the whole
/// `smoother:` map.
const ParamTable<SmootherParams>& SmootherParamTable();

}  // namespace roamer::estimation

namespace roamer {
// The names of the smoother's enums, in this one place (config files, CLI, logs, JSON).
template <>
struct EnumNames<estimation::FusionMode> {
  static constexpr std::pair<estimation::FusionMode, const char*> kValues[] = {
      {estimation::FusionMode::kLI, "LI"}, {estimation::FusionMode::kRI, "RI"}, {estimation::FusionMode::kLRI, "LRI"}};
};
template <>
struct EnumNames<estimation::RadarFactorType> {
  static constexpr std::pair<estimation::RadarFactorType, const char*> kValues[] = {
      {estimation::RadarFactorType::kForward, "forward"}, {estimation::RadarFactorType::kRadial, "radial"}};
};
template <>
struct EnumNames<estimation::NodePolicy> {
  static constexpr std::pair<estimation::NodePolicy, const char*> kValues[] = {
      {estimation::NodePolicy::kGrid, "grid"}, {estimation::NodePolicy::kPerImu, "per_imu"}};
};
template <>
struct EnumNames<estimation::LinearSolver> {
  static constexpr std::pair<estimation::LinearSolver, const char*> kValues[] = {
      {estimation::LinearSolver::kDenseSchur, "dense_schur"},
      {estimation::LinearSolver::kSparseNormalCholesky, "sparse_normal_cholesky"},
      {estimation::LinearSolver::kDenseQr, "dense_qr"},
      {estimation::LinearSolver::kBlockElimination, "block_elimination"}};
};
}  // namespace roamer
