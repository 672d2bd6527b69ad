#pragma once
// ImuCanReaderNode: CAN frames (SocketCAN or a candump log) → XsensImuPipeline → "roamer/imu",
// or (source ros2_imu) ROS 2 sensor_msgs/Imu → Ros2ImuPipeline → "roamer/imu".
// No decoding or timing logic lives here: it reads frames, feeds the core, publishes, counts.
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "roamer/can/frame_source.h"
#include "roamer/can/ros2_imu_pipeline.h"
#include "roamer/can/xsens_imu_pipeline.h"
#include "roamer/config/imu_can_yaml.h"
#include "roamer/service/replay_gate.h"
#include "roamer/service/service.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "ros2_msgs/sensor_msgsPubSubTypes.h"

namespace roamer {

class ImuCanReaderNode : public service::Node {
 public:
  explicit ImuCanReaderNode(service::Context& ctx);
  /// vehicle.yaml and the Xsens config describe one sensor: throws if rate or scales differ.
  static void CheckAgainstVehicle(const can::XsensCanConfig& x, const ImuNoiseSpec& imu);
  void Spin() override;
  void UpdateHealth(int64_t now_ns) override;

 private:
  void LogSourceMessages();
  void Publish();
  // source ros2_imu: sensor_msgs/Imu from a ROS 2 driver instead of CAN frames.
  void SpinRos2();
  void UpdateRos2Health(int64_t now_ns);

  service::Context& ctx_;
  config::ImuCanReaderParams params_;
  std::unique_ptr<can::CanFrameSource> source_;
  std::unique_ptr<can::XsensImuPipeline> pipeline_;
  std::unique_ptr<transport::Writer<msg::ImuPubSubType>> writer_;
  std::vector<can::TimedFrame> frames_;
  std::vector<can::ImuOutput> out_;
  uint32_t out_seq_ = 0;
  uint64_t write_failed_ = 0;
  service::RateMeter frame_rate_;
  service::RateMeter output_rate_;
  int64_t start_ns_ = 0;
  int64_t last_output_ns_ = 0;
  service::ReplayGate gate_;  // candump replay only
  can::ClockState logged_state_ = can::ClockState::kStarting;
  uint64_t logged_resets_ = 0;

  std::unique_ptr<can::Ros2ImuPipeline> ros2_pipeline_;
  std::mutex ros2_mu_;
  std::condition_variable ros2_cv_;
  std::deque<can::Ros2ImuInput> ros2_queue_;  // callback → Spin, bounded
  uint64_t ros2_queue_overflows_ = 0;
  service::RateMeter ros2_rate_;
  // Last, so it is destroyed first: no callback runs into the members above once they are gone.
  std::unique_ptr<transport::Reader<sensor_msgs::msg::dds_::Imu_PubSubType>> ros2_reader_;
};

}  // namespace roamer
