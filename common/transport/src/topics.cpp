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
      {kTopicStateBackup, "roamer::msg::State"},
  };
  for (const auto& e : kEntries)
    if (std::strcmp(e.topic, topic) == 0) return e.type;
  return nullptr;
}

}  // namespace roamer::transport
