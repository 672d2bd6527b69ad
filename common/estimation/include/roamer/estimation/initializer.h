#pragma once
// Static initialisation (paper, "Initialization"): ~1 s of IMU data at rest gives roll and pitch
// (at rest the specific force is gravity's reaction, f_I = R_world_imuᵀ (0, 0, g)),
// the gravity magnitude (its norm) and the gyroscope bias (the mean rate; Earth rate, 7e-5 rad/s,
// is absorbed into it). Yaw and position are unobservable and set to 0; the accelerometer bias is
// not separable from tilt at rest and starts at 0 with a prior (SmootherParams).
//
// The segment slides: samples older than duration_s before the newest are discarded, and the
// estimate is produced only when the whole segment is still (per-axis standard deviations below
// the thresholds), so a vehicle that starts moving before 1 s simply delays initialisation.
#include <deque>
#include <optional>
#include <string>

#include "roamer/core/measurements.h"
#include "roamer/estimation/smoother_params.h"

namespace roamer::estimation {

struct InitialEstimate {
  int64_t stamp_ns = 0;               ///< time of the last sample of the rest segment [ns]
  Mat3 R_world_imu = Mat3::Identity();///< roll/pitch from gravity, yaw 0
  double gravity_mps2 = 9.80665;      ///< |mean specific force| [m/s²]
  Vec3 gyro_bias_radps = Vec3::Zero();///< mean angular rate, IMU frame [rad/s]
  Vec3 accel_std_mps2 = Vec3::Zero(); ///< per-axis std over the segment (diagnostic)
  Vec3 gyro_std_radps = Vec3::Zero();
  int samples = 0;
};

class StaticInitializer {
 public:
  explicit StaticInitializer(const InitializerParams& params) : params_(params) {}

  /// Adds one sample (time-ordered; older or duplicate stamps are ignored and counted).
  /// Returns the estimate once a full still segment is available.
  std::optional<InitialEstimate> AddImu(const ImuSample& s);
  void Reset() { samples_.clear(); }
  /// Why the last AddImu did not initialise ("collecting", "moving: gyro std …").
  const char* LastReason() const { return reason_; }
  uint64_t ignored_samples() const { return ignored_; }

  /// The estimate from a given set of samples, no stillness test (exposed for tests).
  static InitialEstimate Estimate(const std::deque<ImuSample>& samples);

 private:
  InitializerParams params_;
  std::deque<ImuSample> samples_;
  const char* reason_ = "collecting";
  uint64_t ignored_ = 0;
};

/// In-motion initialisation from radar radial speeds and the IMU, without a prior state (a smoother
/// restarted with no state backup while driving). Over the last window_s:
///  * gyro integration gives ΔR_t = R_{I_e}ᵀ R_{I_t}, the attitude at t relative to the newest
///    sample's frame I_e (the gyro bias is unknown here and taken as 0: ≤ 0.005 rad/s over 0.6 s
///    is ≤ 0.2° of attitude error);
///  * the velocity in the non-rotating frame I_e is modelled v(t) = v₀ + (t − t_e) a₀, so each
///    valid beam at t_i (bearing u_i in the radar frame, radial speed v_d,i = −u_iᵀ v_R) gives one
///    linear equation  −u_iᵀ R_ri (ΔR_iᵀ (v₀ + τ_i a₀) + ω_i × p_ir) = v_d,i  in x = [v₀; a₀];
///    weak rows (σ 1 m/s, 2 m/s²) on the vertical components keep it conditioned (the beams span
///    only a few degrees of elevation); solved by least squares, beams beyond 3 × max(RMS, 0.1 m/s)
///    (movers) dropped once and solved again;
///  * gravity in I_e: g = a₀ − mean(ΔR_t f_t) (specific force f = a − g), its direction gives roll
///    and pitch; its magnitude checks the fit (min/max_gravity_mps2); params.gravity_mps2 is used.
/// Yaw and position are the gauge (0: a new world frame, the state says so with kFlagInMotionInit).
struct InMotionEstimate {
  int64_t stamp_ns = 0;                ///< newest IMU sample of the window [ns]
  Mat3 R_world_imu = Mat3::Identity(); ///< roll/pitch from the gravity direction, yaw 0
  Vec3 v_imu_mps = Vec3::Zero();       ///< velocity at stamp_ns in the IMU frame [m/s]
  Mat3 v_cov_imu = Mat3::Identity();   ///< its least-squares covariance (residual-scaled) [m²/s²]
  Vec3 accel_imu_mps2 = Vec3::Zero();  ///< fitted acceleration a₀ (frame I_e) [m/s²]
  double gravity_fit_mps2 = 0.0;       ///< |g| of the fit (diagnostic)
  double residual_rms_mps = 0.0;
  int beams = 0;                       ///< beams used after outlier removal
};

class InMotionInitializer {
 public:
  InMotionInitializer(const InitializerParams& params, const Pose3& T_imu_radar)
      : params_(params), T_imu_radar_(T_imu_radar) {}
  void AddImu(const ImuSample& s);
  /// Valid beams only (invalid ones are ignored).
  void AddRadar(const RadarVelocityMeasurement& m);
  /// The estimate over the window ending at the newest IMU sample, or nothing (LastReason()).
  std::optional<InMotionEstimate> TryEstimate();
  const std::string& LastReason() const { return reason_; }

 private:
  InitializerParams params_;
  Pose3 T_imu_radar_;
  std::deque<ImuSample> imu_;
  std::deque<RadarVelocityMeasurement> radar_;
  std::string reason_ = "collecting";
};

}  // namespace roamer::estimation
