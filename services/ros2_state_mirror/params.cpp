#include "ros2_mirror_params.h"

#include "roamer/config/param_table_yaml.h"
#include "roamer/transport/topics.h"

namespace roamer {

Ros2MirrorParams LoadRos2Mirror(const config::ParamReader& config) {
  const config::ParamReader r = config.Child("mirror");
  Ros2MirrorParams p;
  config::LoadTable(r, Ros2MirrorParamTable(), &p);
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
