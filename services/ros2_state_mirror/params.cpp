#include "params.h"

#include "roamer/transport/topics.h"

namespace roamer {

Ros2MirrorParams LoadRos2Mirror(const config::ParamReader& config) {
  const config::ParamReader r = config.Child("mirror");
  Ros2MirrorParams p;
  r.GetOr("odometry_topic", &p.odometry_topic);
  r.GetOr("odometry_rate_hz", &p.odometry_rate_hz);
  r.GetOr("tf_topic", &p.tf_topic);
  r.GetOr("tf_rate_hz", &p.tf_rate_hz);
  r.GetOr("world_frame_id", &p.world_frame_id);
  r.GetOr("body_frame_id", &p.body_frame_id);
  if (!(p.odometry_rate_hz > 0.0 && p.odometry_rate_hz <= 1000.0))
    r.Fail("odometry_rate_hz", "must be in (0, 1000]");
  if (!(p.tf_rate_hz >= 0.0 && p.tf_rate_hz <= 1000.0)) r.Fail("tf_rate_hz", "must be in [0, 1000]");
  if (p.world_frame_id.empty()) r.Fail("world_frame_id", "must not be empty");
  if (p.body_frame_id.empty() || p.body_frame_id == p.world_frame_id)
    r.Fail("body_frame_id", "must be non-empty and differ from world_frame_id");
  auto odom = transport::Ros2DdsTopic(p.odometry_topic);
  if (!odom) r.Fail("odometry_topic", odom.reason);
  auto tf = transport::Ros2DdsTopic(p.tf_topic);
  if (!tf) r.Fail("tf_topic", tf.reason);
  p.odometry_dds_topic = *odom;
  p.tf_dds_topic = *tf;
  return p;
}

}  // namespace roamer
