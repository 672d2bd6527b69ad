#include "roamer/lidar/source_params.h"

#include <cmath>
#include <cstdio>

namespace roamer::lidar {

namespace {
// Dotted-quad IPv4 check without socket headers (this library stays free of I/O).
bool IsIpv4(const std::string& s) {
  unsigned a[4];
  char tail = 0;
  if (std::sscanf(s.c_str(), "%3u.%3u.%3u.%3u%c", &a[0], &a[1], &a[2], &a[3], &tail) != 4)
    return false;
  for (unsigned v : a)
    if (v > 255) return false;
  return true;
}
}  // namespace

const char* ToString(ReplayMode m) {
  switch (m) {
    case ReplayMode::kRealTime:
      return "realtime";
    case ReplayMode::kRate:
      return "rate";
    case ReplayMode::kAsFastAsPossible:
      return "as_fast_as_possible";
  }
  return "unknown";
}

const char* ToString(LidarSourceType t) {
  switch (t) {
    case LidarSourceType::kTumFile:
      return "tum_file";
    case LidarSourceType::kUdp:
      return "udp";
    case LidarSourceType::kRos2Odometry:
      return "ros2_odometry";
  }
  return "unknown";
}

Status LidarFileSourceParams::Validate() const {
  if (path.empty()) return Status::Error("file.path: must not be empty");
  if (mode == ReplayMode::kRate && (!std::isfinite(rate_factor) || rate_factor <= 0.0))
    return Status::Error("file.rate_factor: must be > 0");
  if (!std::isfinite(start_offset_s) || start_offset_s < 0.0)
    return Status::Error("file.start_offset_s: must be >= 0");
  if (!std::isfinite(output_latency_s) || output_latency_s < 0.0)
    return Status::Error("file.output_latency_s: must be >= 0");
  if (!std::isfinite(start_at_unix_s) || start_at_unix_s < 0.0)
    return Status::Error("file.start_at_unix_s: must be >= 0");
  if (!std::isfinite(quat_unit_tol) || quat_unit_tol <= 0.0 || quat_unit_tol > 0.1)
    return Status::Error("file.quat_unit_tol: must be in (0, 0.1]");
  return Status::Ok();
}

Status LidarUdpSourceParams::Validate() const {
  if (!IsIpv4(bind_address))
    return Status::Error("udp.bind_address: not an IPv4 address: '" + bind_address + "'");
  if (port < 0 || port > 65535) return Status::Error("udp.port: must be in [0, 65535]");
  if (receive_buffer_bytes < 4096)
    return Status::Error("udp.receive_buffer_bytes: must be >= 4096");
  return Status::Ok();
}

Status LidarRos2SourceParams::Validate() const {
  if (topic.empty() || topic[0] != '/')
    return Status::Error("ros2.topic: must be an absolute ROS 2 name ('/Odometry'), got '" + topic +
                         "'");
  if (child_frame_to_imu != "T_imu_lidar" && child_frame_to_imu != "identity" &&
      child_frame_to_imu != "custom")
    return Status::Error("ros2.child_frame_to_imu: expected 'T_imu_lidar', 'identity' or 'custom', got '" +
                         child_frame_to_imu + "'");
  if (queue_depth < 1 || queue_depth > 100000)
    return Status::Error("ros2.queue_depth: must be in [1, 100000]");
  return Status::Ok();
}

Status LidarSourceParams::Validate() const {
  switch (type) {
    case LidarSourceType::kTumFile:
      return file.Validate();
    case LidarSourceType::kUdp:
      return udp.Validate();
    case LidarSourceType::kRos2Odometry:
      return ros2.Validate();
  }
  return Status::Error("type: unknown");
}

}  // namespace roamer::lidar
