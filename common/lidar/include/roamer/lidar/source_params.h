#pragma once
// Parameters of the pose sources (plain data, no I/O; the sources live in roamer_lidar_io).
#include <cstdint>
#include <string>

#include "roamer/core/param_table.h"
#include "roamer/core/status.h"

namespace roamer::lidar {

/// How a TUM pose-stream file is replayed.
enum class ReplayMode : uint8_t {
  kRealTime = 0,          ///< pose i released at start + (t_i − t_first) (rate 1)
  kRate = 1,              ///< as kRealTime with the time axis divided by rate_factor
  kAsFastAsPossible = 2,  ///< no waiting at all
};
const char* ToString(ReplayMode m);
enum class LidarSourceType : uint8_t { kTumFile = 0, kUdp = 1, kRos2Odometry = 2 };
const char* ToString(LidarSourceType t);

}  // namespace roamer::lidar

namespace roamer {
template <>
struct EnumNames<lidar::ReplayMode> {
  static constexpr std::pair<lidar::ReplayMode, const char*> kValues[] = {
      {lidar::ReplayMode::kRealTime, "realtime"},
      {lidar::ReplayMode::kRate, "rate"},
      {lidar::ReplayMode::kAsFastAsPossible, "as_fast_as_possible"}};
};
template <>
struct EnumNames<lidar::LidarSourceType> {
  static constexpr std::pair<lidar::LidarSourceType, const char*> kValues[] = {
      {lidar::LidarSourceType::kTumFile, "tum_file"},
      {lidar::LidarSourceType::kUdp, "udp"},
      {lidar::LidarSourceType::kRos2Odometry, "ros2_odometry"}};
};
}  // namespace roamer

namespace roamer::lidar {

struct LidarFileSourceParams {
  std::string path;  ///< TUM file: "t x y z qx qy qz qw", absolute T_{O L}
  ReplayMode mode = ReplayMode::kRealTime;
  double rate_factor = 1.0;     ///< kRate: 2 = twice as fast as recorded [-]
  double start_offset_s = 0.0;  ///< skip poses earlier than first stamp + offset [s]
  /// The file holds scan *sample* times; a real odometry publishes each pose some time later.
  /// In the timed modes pose i is released at (t_i − t_first + output_latency_s) / rate after
  /// the start (the stamps are not changed) [s].
  double output_latency_s = 0.0;
  /// Host time [s since the Unix epoch] at which the first replayed sample time is due, so that
  /// several replaying processes share one time line; 0 = when the first pose is read.
  double start_at_unix_s = 0.0;
  double quat_unit_tol = 1e-3;  ///< lines with |‖q‖ − 1| above are rejected [-]
  Status Validate() const;
};

struct LidarUdpSourceParams {
  std::string bind_address = "127.0.0.1";  ///< IPv4 address to listen on (loopback by default)
  int port = 47011;                        ///< UDP port; 0 = ephemeral (tests)
  int receive_buffer_bytes = 1 << 20;      ///< SO_RCVBUF request [bytes]
  Status Validate() const;
};

/// A ROS 2 nav_msgs/Odometry topic (the DDS reader lives in the service: this library has no DDS).
struct LidarRos2SourceParams {
  std::string topic = "/Odometry";  ///< absolute ROS 2 topic name; the DDS topic is "rt" + topic
  /// What T_imu_lidar of the chain is: "T_imu_lidar" (vehicle.yaml: the message's child frame is
  /// the LiDAR), "identity" (the child frame is our IMU frame), or "custom" (custom_T_imu_child).
  std::string child_frame_to_imu = "T_imu_lidar";
  std::string frame_id;        ///< expected header.frame_id; empty = any
  std::string child_frame_id;  ///< expected child_frame_id; empty = the first message's
  int queue_depth = 100;       ///< messages held between the DDS callback and the chain
  Status Validate() const;
};

struct LidarSourceParams {
  LidarSourceType type = LidarSourceType::kTumFile;
  LidarFileSourceParams file;  ///< used if type == kTumFile
  LidarUdpSourceParams udp;    ///< used if type == kUdp
  LidarRos2SourceParams ros2;  ///< used if type == kRos2Odometry
  Status Validate() const;
};

/// The lidar bridge file's `source:` map (keys relative to it): type and the three sub-maps,
/// each read and range-checked whatever the type, so a typo in an unused one is caught. The
/// ros2 map's custom_T_imu_child is a pose (a structured value), read by the loader.
const ParamTable<LidarSourceParams>& LidarSourceParamTable();

}  // namespace roamer::lidar
