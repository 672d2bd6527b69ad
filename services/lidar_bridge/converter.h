#pragma once
// The only file of the LiDAR bridge that sees both the IDL type and the core type.
#include <cstdint>

#include "roamer/core/measurements.h"
#include "roamer/lidar/ros2_odometry.h"
#include "roamer_msgs/LidarOdometry.h"
#include "ros2_msgs/nav_msgs.h"

namespace roamer::lidar_bridge {

/// Core measurement → topic sample (header: stamp = current scan time, frame "imu", `seq`).
msg::LidarOdometry ToMsg(const LidarOdometryMeasurement& m, uint32_t seq);
/// ROS 2 nav_msgs/Odometry → the converter's plain input (a copy, nothing checked yet).
lidar::Ros2OdometryInput FromRos2(const nav_msgs::msg::dds_::Odometry_& m);

}  // namespace roamer::lidar_bridge
