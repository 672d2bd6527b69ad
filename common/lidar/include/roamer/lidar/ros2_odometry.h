#pragma once
// Ros2OdometryConverter: one ROS 2 nav_msgs/Odometry (as plain data: this library knows no DDS)
// → one LidarPoseSample for the LidarOdometryChain.
//
// nav_msgs/Odometry carries the pose of child_frame_id (the body: FAST-LIO2's "body", KISS-ICP's
// "base_link", ...) in header.frame_id (the odometry's origin O: "camera_init", "odom"), and a
// 6×6 covariance in ROS order (x, y, z, rot x, rot y, rot z), expressed in header.frame_id
// (REP 103/105: "the pose in this message should be specified in the coordinate frame given by
// header.frame_id"). The chain wants the covariance of the increment as a right perturbation in
// the body frame, ordered [rot; trans]. With R = R_odom_body and B = blkdiag(Rᵀ, Rᵀ) and the
// reordering P (rows 3..5 first), Σ_body = B P Σ_ros Pᵀ Bᵀ: a small world-frame error
// δθ_O, δp_O is the body-frame error Rᵀδθ_O, Rᵀδp_O.
//
// The message holds the covariance of the *absolute* pose; what an odometry puts there differs
// (FAST-LIO2: the filter's current-state covariance; KISS-ICP: nothing). `from_source` takes it,
// rotated as above, as the covariance of the increment since the previous message: right for
// odometries that publish their per-scan registration covariance, too small or too large
// otherwise (then use the configured one: covariance.mode constant). An all-zero covariance means
// "not given" (has_covariance = false, the chain falls back to the configured one and counts it).
//
// Resets: a changed header.frame_id is a new odometry origin (reset_flag: the chain starts a new
// chain, counted as upstream_flag); the other resets (jumps, stamps going back) the chain detects
// as for every source. A changed child_frame_id is rejected: the configured extrinsic belongs to
// one body frame. ROS 2 messages carry no sequence number (has_seq = false).
#include <array>
#include <cstdint>
#include <string>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"
#include "roamer/lidar/lidar_types.h"

namespace roamer::lidar {

/// The fields of nav_msgs/Odometry the bridge uses, as received (nothing normalised).
struct Ros2OdometryInput {
  int32_t stamp_sec = 0;        ///< header.stamp.sec [s]
  uint32_t stamp_nanosec = 0;   ///< header.stamp.nanosec [ns], must be < 1e9
  std::string frame_id;         ///< header.frame_id: the odometry frame O
  std::string child_frame_id;   ///< the body frame whose pose is given
  Vec3 position = Vec3::Zero();                   ///< body origin in O [m]
  std::array<double, 4> orientation_xyzw{0, 0, 0, 1};  ///< rotation body → O, as received
  std::array<double, 36> pose_covariance{};       ///< ROS order (x y z rx ry rz), frame O
};

/// Why a message was dropped before it reached the chain (the chain counts the rest).
enum class Ros2OdometryReject : uint8_t {
  kNone = 0,
  kBadStamp = 1,             ///< nanosec ≥ 1e9 or a negative time
  kChildFrameMismatch = 2,   ///< child_frame_id is not the configured (or first seen) one
  kFrameMismatch = 3,        ///< header.frame_id is not the configured one (when configured)
  kBadCovariance = 4,        ///< non-finite, asymmetric or a negative variance
  kCount = 5,
};
const char* ToString(Ros2OdometryReject r);

struct Ros2OdometryParams {
  /// Expected header.frame_id; empty = any (a change still counts as a reset).
  std::string frame_id;
  /// Expected child_frame_id; empty = the first message's.
  std::string child_frame_id;
};

struct Ros2OdometryCounters {
  uint64_t messages = 0;       ///< every Convert()
  uint64_t frame_changes = 0;  ///< header.frame_id changed (odometry reset)
  uint64_t without_covariance = 0;  ///< all-zero covariance ("not given")
  std::array<uint64_t, static_cast<size_t>(Ros2OdometryReject::kCount)> rejected{};
};

class Ros2OdometryConverter {
 public:
  explicit Ros2OdometryConverter(Ros2OdometryParams params) : params_(std::move(params)) {}
  /// Fills *out (untouched on rejection) and returns why the message was dropped, or kNone.
  Ros2OdometryReject Convert(const Ros2OdometryInput& in, LidarPoseSample* out);
  const Ros2OdometryCounters& counters() const { return counters_; }

  /// Σ_body [rot; trans] from a ROS pose covariance (x y z rx ry rz) in O, R = R_odom_body.
  static Mat6 CovarianceToBody(const std::array<double, 36>& ros_cov, const Mat3& R_odom_body);

 private:
  Ros2OdometryParams params_;
  Ros2OdometryCounters counters_;
  std::string frame_id_;        // header.frame_id of the previous accepted message
  std::string child_frame_id_;  // locked body frame
};

}  // namespace roamer::lidar
