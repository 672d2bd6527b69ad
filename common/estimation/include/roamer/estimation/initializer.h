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

}  // namespace roamer::estimation
