// roamer_imu_can_reader: IMU/CAN reader: Xsens MTi over SocketCAN or candump replay -> Imu at 400
// Hz.
#include "node.h"
#include "roamer/service/service.h"

int main(int argc, char** argv) {
  return roamer::service::RunService(
      argc, argv,
      {"imu_can_reader",
       "IMU/CAN reader: Xsens MTi over SocketCAN or candump replay -> Imu at 400 Hz",
       [](const roamer::service::Context& ctx) {
         roamer::ImuCanReaderNode::CheckAgainstVehicle(roamer::config::LoadImuCanReader(ctx.config()).xsens,
                                                       ctx.vehicle().imu);
       }},
      [](roamer::service::Context& ctx) {
        return std::make_unique<roamer::ImuCanReaderNode>(ctx);
      });
}
