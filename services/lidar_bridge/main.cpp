// roamer_lidar_bridge: LiDAR odometry bridge: external LIO poses -> relative poses in the IMU frame.
#include "node.h"
#include "roamer/service/service.h"

int main(int argc, char** argv) {
  return roamer::service::RunService(
      argc, argv, {"lidar_bridge", "LiDAR odometry bridge: external LIO poses -> relative poses in the IMU frame",
       [](const roamer::service::Context& ctx) {
         (void)roamer::config::LoadLidarBridge(ctx.config(), ctx.vehicle(), ctx.config_dir());
       }},
      [](roamer::service::Context& ctx) { return std::make_unique<roamer::LidarBridgeNode>(ctx); });
}
