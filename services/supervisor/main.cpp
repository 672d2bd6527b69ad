// roamer_supervisor: Supervisor: sensor dropout/degradation detection -> SensorStatus.
#include "node.h"
#include "roamer/service/service.h"

int main(int argc, char** argv) {
  return roamer::service::RunService(
      argc, argv, {"supervisor", "Supervisor: sensor dropout/degradation detection -> SensorStatus",
       [](const roamer::service::Context& ctx) { (void)roamer::SupervisorNode::LoadParams(ctx.config()); }},
      [](roamer::service::Context& ctx) { return std::make_unique<roamer::SupervisorNode>(ctx); });
}
