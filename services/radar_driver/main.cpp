// roamer_radar_driver: Radar driver: range-Doppler beams -> CA-CFAR -> consensus radial speed.
#include "node.h"
#include "roamer/service/service.h"

int main(int argc, char** argv) {
  return roamer::service::RunService(
      argc, argv, {"radar_driver", "Radar driver: range-Doppler beams -> CA-CFAR -> consensus radial speed",
       [](const roamer::service::Context& ctx) {
         (void)roamer::config::LoadRadarDriver(ctx.config(), ctx.config_dir());
       }},
      [](roamer::service::Context& ctx) { return std::make_unique<roamer::RadarDriverNode>(ctx); });
}
