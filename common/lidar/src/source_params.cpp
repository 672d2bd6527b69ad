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

const char* ToString(ReplayMode m) { return EnumName(m); }

const char* ToString(LidarSourceType t) { return EnumName(t); }

const ParamTable<LidarSourceParams>& LidarSourceParamTable() {
  using P = LidarSourceParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, type, "type", "", Range::Any(), "where poses come from; its map (file, udp or ros2) applies"),
      ROAMER_PARAM(P, file.path, "file.path", "", Range::Any(), "TUM pose stream t x y z qx qy qz qw (absolute T_odom_lidar; relative: to the config file)"),
      ROAMER_PARAM(P, file.mode, "file.mode", "", Range::Any(), "replay pacing"),
      ROAMER_PARAM(P, file.rate_factor, "file.rate_factor", "", Range::OpenClosed(0, 1000), "mode rate: 2 = twice as fast as recorded"),
      ROAMER_PARAM(P, file.start_offset_s, "file.start_offset_s", "s", Range::Closed(0, 1e6), "skip poses earlier than the first stamp + this (bound: 1e6 s)"),
      ROAMER_PARAM(P, file.output_latency_s, "file.output_latency_s", "s", Range::Closed(0, 10), "release each pose this long after its sample time (bound: 10 s)"),
      ROAMER_PARAM(P, file.start_at_unix_s, "file.start_at_unix_s", "s", Range::Closed(0, 9.2e9), "host time the first replayed pose is due; 0: when the first pose is read"),
      ROAMER_PARAM(P, file.quat_unit_tol, "file.quat_unit_tol", "", Range::OpenClosed(0, 0.1), "lines with |norm(q) - 1| above this are rejected"),
      ROAMER_PARAM(P, udp.bind_address, "udp.bind_address", "", Range::Any(), "IPv4 address to listen on (loopback by default)"),
      ROAMER_PARAM(P, udp.port, "udp.port", "", Range::Closed(0, 65535), "UDP port (0: ephemeral)"),
      ROAMER_PARAM(P, udp.receive_buffer_bytes, "udp.receive_buffer_bytes", "bytes", Range::Closed(4096, 1 << 30), "SO_RCVBUF request"),
      ROAMER_PARAM(P, ros2.topic, "ros2.topic", "", Range::Any(), "absolute ROS 2 name of the nav_msgs/Odometry topic (DDS topic rt/...)"),
      ROAMER_PARAM(P, ros2.child_frame_to_imu, "ros2.child_frame_to_imu", "", Range::Any(), "the message's child frame in the IMU frame: T_imu_lidar (vehicle.yaml), identity or custom (custom_T_imu_child)"),
      ROAMER_PARAM(P, ros2.frame_id, "ros2.frame_id", "", Range::Any(), "expected header.frame_id; empty: any (a change is an odometry reset)"),
      ROAMER_PARAM(P, ros2.child_frame_id, "ros2.child_frame_id", "", Range::Any(), "expected child_frame_id; empty: the first message's"),
      ROAMER_PARAM(P, ros2.queue_depth, "ros2.queue_depth", "", Range::Closed(1, 100000), "messages held between the DDS callback and the chain"),
  };
  return t;
}

namespace {
/// The first range violation among the table rows of one sub-map (`prefix`), checked on a
/// LidarSourceParams holding `sub`.
template <class S, class F>
Status FirstViolation(const S& sub, const std::string& prefix, F sub_of) {
  LidarSourceParams whole;
  sub_of(whole) = sub;
  for (const Param<LidarSourceParams>& row : LidarSourceParamTable()) {
    if (row.key.rfind(prefix, 0) != 0 || !row.range.Bounded()) continue;
    const double v = ParamNumber(row, whole);
    if (!row.range.Contains(v)) return Status::Error(row.key + ": " + RangeViolation(row, v));
  }
  return Status::Ok();
}
}  // namespace

Status LidarFileSourceParams::Validate() const {
  if (path.empty()) return Status::Error("file.path: must not be empty");
  return FirstViolation(*this, "file.", [](LidarSourceParams& p) -> LidarFileSourceParams& { return p.file; });
}

Status LidarUdpSourceParams::Validate() const {
  if (!IsIpv4(bind_address))
    return Status::Error("udp.bind_address: not an IPv4 address: '" + bind_address + "'");
  return FirstViolation(*this, "udp.", [](LidarSourceParams& p) -> LidarUdpSourceParams& { return p.udp; });
}

Status LidarRos2SourceParams::Validate() const {
  if (topic.empty() || topic[0] != '/')
    return Status::Error("ros2.topic: must be an absolute ROS 2 name ('/Odometry'), got '" + topic +
                         "'");
  if (child_frame_to_imu != "T_imu_lidar" && child_frame_to_imu != "identity" &&
      child_frame_to_imu != "custom")
    return Status::Error("ros2.child_frame_to_imu: expected 'T_imu_lidar', 'identity' or 'custom', got '" +
                         child_frame_to_imu + "'");
  return FirstViolation(*this, "ros2.", [](LidarSourceParams& p) -> LidarRos2SourceParams& { return p.ros2; });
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
