#pragma once
// The ROS 2 mirror's keys (config/ros2_state_mirror.yaml, map `mirror:`) as one parameter table
// (roamer/core/param_table.h; ros2_mirror_params.cpp, no DDS, so roamer_config_doc documents it).
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/core/param_table.h"

namespace roamer {

struct Ros2MirrorParams {
  std::string odometry_topic = "/roamer/odometry";  ///< absolute ROS 2 name
  double odometry_rate_hz = 100.0;                  ///< on the sample-time axis [Hz]
  std::string tf_topic = "/tf";                     ///< absolute ROS 2 name
  double tf_rate_hz = 10.0;                         ///< 0 = no transforms [Hz]
  std::string world_frame_id = "roamer_world";      ///< odometry header.frame_id, tf parent
  std::string body_frame_id = "roamer_imu";         ///< odometry child_frame_id, tf child
  std::string odometry_dds_topic;                   ///< "rt" + odometry_topic (derived)
  std::string tf_dds_topic;                         ///< "rt" + tf_topic (derived)
};

/// Keys relative to `mirror:` (the derived DDS topic names are not keys).
const ParamTable<Ros2MirrorParams>& Ros2MirrorParamTable();

/// Reads `mirror:` of `r` (the whole service file); throws ConfigError naming the key.
Ros2MirrorParams LoadRos2Mirror(const config::ParamReader& r);

}  // namespace roamer
