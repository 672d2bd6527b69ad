#include "roamer/transport/topics.h"

#include <cstring>

namespace roamer::transport {

const char* TypeOfTopic(const char* topic) {
  struct Entry {
    const char* topic;
    const char* type;
  };
  static const Entry kEntries[] = {
      {kTopicImu, "roamer::msg::Imu"},
      {kTopicRadarVelocity, "roamer::msg::RadarVelocity"},
      {kTopicLidarOdometry, "roamer::msg::LidarOdometry"},
      {kTopicState, "roamer::msg::State"},
      {kTopicStateSmoothed, "roamer::msg::State"},
      {kTopicSensorStatus, "roamer::msg::SensorStatus"},
      {kTopicHealth, "roamer::msg::ServiceHealth"},
      {kTopicEstimatorStatus, "roamer::msg::EstimatorStatus"},
      {kTopicStateBackup, "roamer::msg::State"},
  };
  for (const auto& e : kEntries)
    if (std::strcmp(e.topic, topic) == 0) return e.type;
  return nullptr;
}

Result<std::string> Ros2DdsTopic(const std::string& ros_name) {
  using R = Result<std::string>;
  if (ros_name.empty() || ros_name[0] != '/')
    return R::Error("ROS 2 topic '" + ros_name + "': must be absolute (start with '/')");
  if (ros_name.size() > 200) return R::Error("ROS 2 topic '" + ros_name + "': too long");
  bool token_start = true;
  for (size_t i = 1; i < ros_name.size(); ++i) {
    const char c = ros_name[i];
    if (c == '/') {
      if (token_start) return R::Error("ROS 2 topic '" + ros_name + "': empty name token");
      token_start = true;
      continue;
    }
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (!alpha && !digit)
      return R::Error("ROS 2 topic '" + ros_name + "': character '" + std::string(1, c) +
                      "' not allowed (only A-Z a-z 0-9 _ and '/')");
    if (token_start && digit)
      return R::Error("ROS 2 topic '" + ros_name + "': a name token starts with a digit");
    token_start = false;
  }
  if (token_start) return R::Error("ROS 2 topic '" + ros_name + "': ends with '/' or is empty");
  return R::Ok("rt" + ros_name);
}

}  // namespace roamer::transport
