#pragma once
// The standard ROS message types this project reads and writes, and conversions between their
// decoded form (msg_codec.h Value) and SI structs. Field access is by name through the parsed
// definition of the file, so a bag whose definitions differ in layout (field order, extra fields)
// still reads correctly; a missing field is an error naming it.
//   sensor_msgs/Imu, nav_msgs/Odometry, geometry_msgs/PoseStamped, geometry_msgs/TwistStamped,
//   sensor_msgs/PointCloud2 (+ sensor_msgs/PointField).
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/bag/msg_codec.h"
#include "roamer/bag/msg_definition.h"
#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::bag {

/// Full definition text (top type and its dependencies, "MSG:" blocks) as a ROS 1 connection or a
/// ROS 2 ros2msg schema carries it. Known types: those in the file comment.
Result<std::string> StandardDefinition(const std::string& type, Dialect dialect);
/// The ROS 1 md5sum of a known type (rosbag and rostopic check it against their own).
std::string StandardMd5(const std::string& type);

/// header.stamp as ns since the epoch (ROS 1 {sec, nsec}, ROS 2 {sec, nanosec}).
Result<int64_t> HeaderStampNs(const Value& msg);

struct ImuReading {
  int64_t stamp_ns = 0;
  std::string frame_id;
  Vec3 angular_velocity = Vec3::Zero();     ///< as stored (rad/s unless the mapping says deg/s)
  Vec3 linear_acceleration = Vec3::Zero();  ///< as stored (m/s² unless the mapping says g)
};
Result<ImuReading> ReadImu(const Value& msg);

struct PoseReading {
  int64_t stamp_ns = 0;
  std::string frame_id, child_frame_id;
  Pose3 pose;                      ///< T_frame_child
  bool has_twist = false;
  Vec3 v_child_mps = Vec3::Zero(); ///< Odometry twist.linear (child frame, ROS convention)
  Vec3 w_child_radps = Vec3::Zero();
};
/// nav_msgs/Odometry or geometry_msgs/PoseStamped (by the schema's top type).
Result<PoseReading> ReadPose(const std::string& type, const Value& msg);

struct TwistReading {
  int64_t stamp_ns = 0;
  std::string frame_id;
  Vec3 linear_mps = Vec3::Zero();
  Vec3 angular_radps = Vec3::Zero();
};
/// geometry_msgs/TwistStamped or nav_msgs/Odometry (its twist).
Result<TwistReading> ReadTwist(const std::string& type, const Value& msg);

/// Which PointCloud2 fields hold what (names as the driver writes them).
struct PointFieldNames {
  std::string x = "x", y = "y", z = "z";
  std::string doppler = "velocity";  ///< radial speed [m/s], ROS/TI sign: positive receding
  std::string snr;                   ///< optional ("" = none)
};
struct CloudPoint {
  double x = 0, y = 0, z = 0;  ///< sensor frame [m]
  double doppler = 0;          ///< [m/s] as stored
  double snr = 0;              ///< as stored (0 if no field)
};
struct CloudReading {
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::vector<CloudPoint> points;
  uint64_t non_finite = 0;  ///< points dropped for a NaN/inf coordinate or speed
};
/// Unpacks a PointCloud2 by field name (FLOAT32/FLOAT64/INT*/UINT* fields, little-endian).
/// Errors: a named field that the cloud lacks (listing those it has), a field past point_step,
/// data shorter than height × row_step, a big-endian cloud.
Result<CloudReading> ReadPointCloud(const Value& msg, const PointFieldNames& names);

// Builders for the exporter (ROS 2 stamps {sec, nanosec}; ROS 1 {sec, nsec}).
Value MakeHeader(Dialect d, int64_t stamp_ns, const std::string& frame_id, uint32_t seq);
Value MakeImu(Dialect d, const ImuReading& r, uint32_t seq);
Value MakeOdometry(Dialect d, const PoseReading& r, uint32_t seq);
Value MakePoseStamped(Dialect d, const PoseReading& r, uint32_t seq);
Value MakeTwistStamped(Dialect d, const TwistReading& r, uint32_t seq);
/// FLOAT32 fields x, y, z, doppler name, snr name (if set), point_step 20 (16 without snr).
Value MakePointCloud(Dialect d, int64_t stamp_ns, const std::string& frame_id, uint32_t seq,
                     const std::vector<CloudPoint>& points, const PointFieldNames& names);

}  // namespace roamer::bag
