#pragma once
// Ros2StateMirrorNode: subscribes roamer/state and republishes it for ROS 2 consumers as
// nav_msgs/Odometry on rt/<odometry_topic> (default rt/roamer/odometry, 100 Hz) and the
// world → body transform on rt/tf (10 Hz), decimated on the sample-time axis. A separate service
// rather than part of the smoother: the smoother's output path stays as it is (no ROS 2 types,
// no extra writes in its 400 Hz callback), and the mirror can be enabled, restarted or killed on
// its own without touching the estimate.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "converter.h"
#include "ros2_mirror_params.h"
#include "roamer/service/service.h"
#include "roamer_msgs/StatePubSubTypes.h"
#include "ros2_msgs/nav_msgsPubSubTypes.h"
#include "ros2_msgs/tf2_msgsPubSubTypes.h"

namespace roamer {

class Ros2StateMirrorNode : public service::Node {
 public:
  explicit Ros2StateMirrorNode(service::Context& ctx);
  ~Ros2StateMirrorNode() override;
  void Spin() override;
  void UpdateHealth(int64_t now_ns) override;

 private:
  void OnState(const msg::State& s);

  service::Context& ctx_;
  Ros2MirrorParams p_;
  ros2_mirror::Frames frames_;
  double omega_variance_radps2_ = 0.0;  // per-sample gyro white noise (vehicle.yaml)
  int64_t odom_period_ns_ = 0, tf_period_ns_ = 0;

  std::mutex mu_;  // the listener thread's state below
  int64_t last_odom_ns_ = 0, last_tf_ns_ = 0;
  bool have_odom_ = false, have_tf_ = false;
  nav_msgs::msg::dds_::Odometry_ odom_;
  tf2_msgs::msg::dds_::TFMessage_ tf_;
  std::atomic<uint64_t> states_in_{0}, odom_out_{0}, tf_out_{0}, unusable_{0}, write_failed_{0};
  service::RateMeter in_rate_, odom_rate_;

  std::unique_ptr<transport::Writer<nav_msgs::msg::dds_::Odometry_PubSubType>> odom_writer_;
  std::unique_ptr<transport::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_writer_;
  std::unique_ptr<transport::Reader<msg::StatePubSubType>> state_reader_;  // last: closed first
};

}  // namespace roamer
