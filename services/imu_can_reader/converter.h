#pragma once
// The only file of the IMU/CAN reader that sees both the IDL type and the core type.
#include <cstdint>

#include "roamer/can/ros2_imu_pipeline.h"
#include "roamer/can/xsens_imu_pipeline.h"
#include "roamer_msgs/Imu.h"
#include "ros2_msgs/sensor_msgs.h"

namespace roamer::imu_can_reader {

/// Core sample → topic sample (header: stamp = mapped sample time, publish time now, frame "imu").
msg::Imu ToMsg(const can::ImuOutput& o, uint32_t seq);
/// ROS 2 sensor_msgs/Imu → the pipeline's plain input (a copy; `receive_ns`: host arrival time).
can::Ros2ImuInput FromRos2(const sensor_msgs::msg::dds_::Imu_& m, int64_t receive_ns);

}  // namespace roamer::imu_can_reader
