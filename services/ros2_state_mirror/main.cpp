// roamer_ros2_state_mirror: our state for ROS 2 tools (rviz2, Foxglove, planners) on the wire.
#include "node.h"
#include "roamer/service/service.h"

int main(int argc, char** argv) {
  return roamer::service::RunService(
      argc, argv,
      {"ros2_state_mirror", "ROS 2 mirror: roamer/state -> rt/roamer/odometry (nav_msgs/Odometry), rt/tf",
       [](const roamer::service::Context& ctx) { (void)roamer::LoadRos2Mirror(ctx.config()); }},
      [](roamer::service::Context& ctx) { return std::make_unique<roamer::Ros2StateMirrorNode>(ctx); });
}
