#pragma once
// The only file of the IMU/CAN reader that sees both the IDL type and the core type.
#include <cstdint>

#include "roamer/can/xsens_imu_pipeline.h"
#include "roamer_msgs/Imu.h"

namespace roamer::imu_can_reader {

/// Core sample → topic sample (header: stamp = mapped sample time, publish time now, frame "imu").
msg::Imu ToMsg(const can::ImuOutput& o, uint32_t seq);
/// Topic sample → core sample (for subscribers and tests).
ImuSample FromMsg(const msg::Imu& m);

}  // namespace roamer::imu_can_reader
