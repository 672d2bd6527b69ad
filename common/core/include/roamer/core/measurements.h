#pragma once
// Core measurement types: plain aggregates exchanged between the core libraries. Services convert
// DDS samples to and from these (services/*/converter.*); the core never sees IDL types.
//
// Frames (see README "Frames and conventions"):
//   world W: gravity along −z (z up), fixed at the estimator's initialisation.
//   IMU   I: x forward, y left, z up (the Xsens sensor frame as mounted).
//   radar R: x boresight, y left, z up; azimuth positive towards +y, elevation positive up.
//   LiDAR L: as mounted; T_imu_lidar in config/vehicle.yaml.
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/core/lie.h"

namespace roamer {

/// Xsens StatusWord clipping flags (MT Low-Level Communication Protocol, "StatusWord"): bit 8..10
/// accelerometer x/y/z, bit 11..13 gyroscope x/y/z. The sensor sets them when an axis exceeds
/// its measurement range; the IMU pipeline also sets them for a sample at or beyond the range
/// configured in vehicle.yaml (or at an int16 limit of the CAN encoding), so a consumer checks
/// one place. A clipped sample is not a measurement of the motion.
inline constexpr uint32_t kImuStatusClipAccelMask = 0x7u << 8;
inline constexpr uint32_t kImuStatusClipGyroMask = 0x7u << 11;
inline constexpr uint32_t kImuStatusClipMask = kImuStatusClipAccelMask | kImuStatusClipGyroMask;

/// One IMU sample (specific force and angular rate), as decoded from the sensor.
struct ImuSample {
  int64_t stamp_ns = 0;       ///< sample time on the host clock [ns]
  uint32_t seq = 0;           ///< sequence number (sensor group counter where available)
  Vec3 accel_mps2 = Vec3::Zero();  ///< specific force in IMU frame [m/s²]
  Vec3 gyro_radps = Vec3::Zero();  ///< angular rate of IMU w.r.t. inertial space, IMU frame [rad/s]
  uint32_t status = 0;        ///< sensor status word bits (Xsens StatusWord; kImuStatusClip*)
};

/// True if the sample is flagged as clipped on any axis (kImuStatusClipMask).
inline bool ImuSampleClipped(const ImuSample& s) { return (s.status & kImuStatusClipMask) != 0; }

/// Why a radar beam did not yield a velocity.
enum class RadarRejectReason : uint8_t {
  kNone = 0,            ///< accepted
  kMalformed = 1,       ///< wrong size, NaN or negative power
  kOutOfOrder = 2,      ///< stamp not after the previous beam's
  kTooFewPixels = 3,    ///< fewer pixels with detections than required
  kNoConsensus = 4,     ///< the mode had fewer votes than required
  kNoDetections = 5,    ///< no pixel had a detection inside the envelope
};
const char* ToString(RadarRejectReason r);

/// The radial speed of one beam after CA-CFAR and consensus (one per beam, valid or not).
struct RadarVelocityMeasurement {
  int64_t stamp_ns = 0;          ///< beam sample time (centre of the dwell) [ns]
  uint32_t seq = 0;              ///< beam sequence number
  double azimuth_rad = 0.0;      ///< beam centre azimuth in radar frame [rad]
  double elevation_rad = 0.0;    ///< beam centre elevation in radar frame [rad]
  double radial_speed_mps = 0.0; ///< v_d = −uᵀ v_R; approaching static targets read negative [m/s]
  double forward_speed_mps = 0.0;///< −v_d / cos(azimuth) [m/s]
  int32_t doppler_bin = -1;      ///< consensus Doppler bin (-1 if none)
  uint16_t votes = 0;            ///< pixels that voted for the consensus bin (pooled)
  uint16_t pixels_with_detections = 0;
  bool valid = false;
  RadarRejectReason reason = RadarRejectReason::kNone;
};

/// Relative motion between two consecutive LiDAR odometry poses, in the IMU frame.
struct LidarOdometryMeasurement {
  int64_t stamp_prev_ns = 0;  ///< sample time of the previous scan [ns]
  int64_t stamp_ns = 0;       ///< sample time of the current scan [ns]
  uint32_t seq = 0;
  uint32_t chain_id = 0;      ///< increments at each odometry reset; no factor spans two chains
  Pose3 T_prev_curr;          ///< T_{I_prev I_curr}: current IMU pose in the previous IMU frame
  Mat6 covariance = Mat6::Identity() * 1e-4;  ///< of the [rotation; translation] tangent [rad², m²]
  float quality = 1.0f;       ///< 0 (useless) … 1 (nominal), from the source if it reports one
};

}  // namespace roamer
