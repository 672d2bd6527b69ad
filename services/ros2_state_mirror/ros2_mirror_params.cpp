#include "ros2_mirror_params.h"

namespace roamer {

const ParamTable<Ros2MirrorParams>& Ros2MirrorParamTable() {
  using P = Ros2MirrorParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, odometry_topic, "odometry_topic", "", Range::Any(), "absolute ROS 2 name of the nav_msgs/Odometry output (DDS topic rt/...)"),
      ROAMER_PARAM(P, odometry_rate_hz, "odometry_rate_hz", "Hz", Range::OpenClosed(0, 1000), "odometry rate on the sample-time axis"),
      ROAMER_PARAM(P, tf_topic, "tf_topic", "", Range::Any(), "absolute ROS 2 name of the tf2_msgs/TFMessage output"),
      ROAMER_PARAM(P, tf_rate_hz, "tf_rate_hz", "Hz", Range::Closed(0, 1000), "transform rate (0: no transforms)"),
      ROAMER_PARAM(P, world_frame_id, "world_frame_id", "", Range::Any(), "odometry header.frame_id and tf parent (not empty)"),
      ROAMER_PARAM(P, body_frame_id, "body_frame_id", "", Range::Any(), "odometry child_frame_id and tf child (not empty, not world_frame_id)"),
  };
  return t;
}

}  // namespace roamer
