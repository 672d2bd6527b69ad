#pragma once
// LidarBridgeNode: pulls absolute poses from the configured source (TUM file replay, UDP, or a
// ROS 2 nav_msgs/Odometry topic),
// runs them through the LidarOdometryChain and publishes each relative factor on
// "roamer/lidar_odometry". No estimation logic here: conversion, counting, publishing.
#include <memory>
#include <string>

#include "roamer/config/lidar_yaml.h"
#include "roamer/lidar/chain.h"
#include "roamer/lidar/pose_source.h"
#include "roamer/service/replay_gate.h"
#include "roamer/service/service.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"

namespace roamer {
namespace lidar_bridge {
class Ros2OdometrySource;
}

class LidarBridgeNode : public service::Node {
 public:
  /// Reads the config (throws ConfigError), opens the source (throws std::runtime_error).
  explicit LidarBridgeNode(service::Context& ctx);
  void Spin() override;
  void UpdateHealth(int64_t now_ns) override;

 private:
  void Handle(const lidar::LidarPoseSample& pose);

  service::Context& ctx_;
  config::LidarBridgeParams params_;
  std::unique_ptr<lidar::PoseSource> source_;
  lidar_bridge::Ros2OdometrySource* ros2_source_ = nullptr;  // source_ when it is ROS 2
  std::unique_ptr<lidar::LidarOdometryChain> chain_;
  std::unique_ptr<transport::Writer<msg::LidarOdometryPubSubType>> writer_;
  service::RateMeter input_rate_, output_rate_;
  uint32_t out_seq_ = 0;
  uint64_t write_failed_ = 0;
  int64_t start_ns_ = 0;
  int64_t last_input_ns_ = 0;  // host time of the last pose from the source
  service::ReplayGate gate_;
  std::string last_logged_error_;
};

}  // namespace roamer
