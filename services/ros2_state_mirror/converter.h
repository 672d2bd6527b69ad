#pragma once
// The only file of the ROS 2 mirror that sees both our State type and the ROS 2 types.
// Conventions (frames, covariance order and mapping): roamer/core/ros_conventions.h.
#include <string>

#include "roamer_msgs/State.h"
#include "ros2_msgs/nav_msgs.h"
#include "ros2_msgs/tf2_msgs.h"

namespace roamer::ros2_mirror {

struct Frames {
  std::string world;  ///< header.frame_id of the odometry, parent of the transform
  std::string body;   ///< child_frame_id (our IMU frame)
};

/// False (nothing written) for a state that cannot be expressed: a non-finite value, a non-unit
/// quaternion, or a stamp outside ROS 2's int32 seconds.
[[nodiscard]] bool ToOdometry(const msg::State& s, const Frames& f, double omega_variance_radps2,
                              nav_msgs::msg::dds_::Odometry_* out);
/// world → body as one TransformStamped in a TFMessage. Same checks as ToOdometry.
[[nodiscard]] bool ToTf(const msg::State& s, const Frames& f, tf2_msgs::msg::dds_::TFMessage_* out);

}  // namespace roamer::ros2_mirror
