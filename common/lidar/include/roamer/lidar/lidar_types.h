#pragma once
// Types shared by the LiDAR odometry bridge core: one absolute pose as the upstream odometry
// reports it, and the reasons a pose is rejected or starts a new chain.
#include <array>
#include <cstdint>

#include "roamer/core/lie.h"

namespace roamer::lidar {

/// One absolute pose of the external LiDAR(-inertial) odometry, as read from a file line or a
/// datagram. The odometry frame O is the upstream process's own origin (it jumps when the
/// upstream process restarts); the body frame is the LiDAR frame L.
struct LidarPoseSample {
  int64_t stamp_ns = 0;  ///< scan sample time on the host clock [ns]
  uint32_t seq = 0;      ///< upstream sequence number (valid only if has_seq)
  bool has_seq = false;  ///< the source carries a sequence number (UDP yes, TUM file no)
  Vec3 p_odom_lidar_m = Vec3::Zero();  ///< position of L in the odometry frame O [m]
  /// Rotation L → O as received (not normalised, so the chain can reject non-unit ones).
  Quat q_odom_lidar = Quat::Identity();
  /// Covariance of the increment since the upstream's previous pose, right perturbation of
  /// T_{L_prev L_curr}, tangent order [rot (rad); trans (m)], LiDAR frame [rad², m²].
  Mat6 covariance_lidar = Mat6::Zero();
  bool has_covariance = false;  ///< covariance_lidar is meaningful
  float quality = 1.0f;         ///< 0 (useless) … 1 (nominal), as reported upstream
  bool reset_flag = false;      ///< upstream announced a restart (its origin is new)
};

/// Why a pose was rejected (dropped and counted; the chain state is unchanged).
enum class PoseRejectReason : uint8_t {
  kNone = 0,
  kNonFinite = 1,          ///< NaN/Inf in stamp, position or quaternion
  kNonUnitQuaternion = 2,  ///< |‖q‖ − 1| above tolerance
  kDuplicate = 3,          ///< same stamp (or same sequence number) as the previous pose
  kOutOfOrder = 4,         ///< stamp slightly before the previous pose (late arrival)
  kLowQuality = 5,         ///< quality below the configured minimum
  kCount = 6,
};
const char* ToString(PoseRejectReason r);

/// Why a new chain was started (no relative factor across it).
enum class ChainStartReason : uint8_t {
  kFirstPose = 0,        ///< the first accepted pose after the bridge started
  kOriginJump = 1,       ///< motion beyond the configured speed/rate bounds for the elapsed time
  kStampBack = 2,        ///< stamp went back by more than the out-of-order tolerance
  kSequenceRestart = 3,  ///< sequence number went back while the stamp moved forward
  kGap = 4,              ///< no pose for longer than the configured maximum gap
  kUpstreamFlag = 5,     ///< the source flagged a reset
  kAfterWithhold = 6,    ///< first pose after the withhold (dropout emulation) window
  kCount = 7,
};
const char* ToString(ChainStartReason r);

}  // namespace roamer::lidar
