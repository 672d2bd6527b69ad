#pragma once
// Ros2OdometrySource: a PoseSource fed by a ROS 2 nav_msgs/Odometry topic ("rt" + the ROS name,
// QoS profile ros2_reader). The DDS callback only copies the message into a bounded queue; Next()
// converts on the caller's thread (Ros2OdometryConverter, roamer/lidar/ros2_odometry.h), so the
// converter and the chain need no locks. A full queue drops the oldest message (counted).
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "roamer/lidar/pose_source.h"
#include "roamer/lidar/ros2_odometry.h"
#include "roamer/lidar/source_params.h"
#include "roamer/transport/dds.h"
#include "ros2_msgs/nav_msgsPubSubTypes.h"

namespace roamer::lidar_bridge {

class Ros2OdometrySource : public lidar::PoseSource {
 public:
  /// Throws std::runtime_error on a bad topic name or a failed reader creation.
  Ros2OdometrySource(transport::Participant& participant, const lidar::LidarRos2SourceParams& p);
  ~Ros2OdometrySource() override;

  lidar::PollStatus Next(lidar::LidarPoseSample* out, int timeout_ms) override;
  const lidar::SourceStats& stats() const override { return stats_; }
  std::string Describe() const override;
  const lidar::Ros2OdometryCounters& converter_counters() const { return converter_.counters(); }
  uint64_t queue_overflows() const;
  int32_t matched_writers() const { return matched_.load(); }

 private:
  lidar::LidarRos2SourceParams params_;
  std::string dds_topic_;
  lidar::Ros2OdometryConverter converter_;
  lidar::SourceStats stats_;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<lidar::Ros2OdometryInput> queue_;
  uint64_t overflows_ = 0;
  std::atomic<int32_t> matched_{0};
  std::unique_ptr<transport::Reader<nav_msgs::msg::dds_::Odometry_PubSubType>> reader_;
};

}  // namespace roamer::lidar_bridge
