// roamer_fusion_smoother: Ceres fixed-lag smoother over IMU, LiDAR and radar -> roamer/state.
#include "node.h"
#include "roamer/service/service.h"

int main(int argc, char** argv) {
  return roamer::service::RunService(
      argc, argv,
      {"fusion_smoother", "Fusion smoother: Ceres fixed-lag smoother over IMU, LiDAR and radar -> State",
       [](const roamer::service::Context& ctx) {
         roamer::estimation::SmootherParams sp;
         (void)roamer::FusionSmootherNode::LoadParams(ctx.config(), &sp);
       }},
      [](roamer::service::Context& ctx) { return std::make_unique<roamer::FusionSmootherNode>(ctx); });
}
