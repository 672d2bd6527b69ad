#include "ros2_odometry_source.h"

#include <chrono>
#include <stdexcept>

#include "converter.h"
#include "roamer/transport/topics.h"

namespace roamer::lidar_bridge {

Ros2OdometrySource::Ros2OdometrySource(transport::Participant& participant,
                                       const lidar::LidarRos2SourceParams& p)
    : params_(p), converter_(lidar::Ros2OdometryParams{p.frame_id, p.child_frame_id}) {
  auto topic = transport::Ros2DdsTopic(p.topic);
  if (!topic) throw std::runtime_error("source.ros2.topic: " + topic.reason);
  dds_topic_ = *topic;
  transport::ReaderEvents ev;
  ev.on_matched = [this](int32_t n) { matched_.store(n); };
  reader_ = participant.CreateReader<nav_msgs::msg::dds_::Odometry_PubSubType>(
      dds_topic_, transport::kRos2Reader,
      [this](const nav_msgs::msg::dds_::Odometry_& m, const transport::SampleMeta&) {
        lidar::Ros2OdometryInput in = FromRos2(m);
        {
          std::lock_guard<std::mutex> lock(mu_);
          if (queue_.size() >= static_cast<size_t>(params_.queue_depth)) {
            queue_.pop_front();
            ++overflows_;
          }
          queue_.push_back(std::move(in));
        }
        cv_.notify_one();
      },
      ev);
}

Ros2OdometrySource::~Ros2OdometrySource() {
  if (reader_) reader_->Close();  // no callback may run into a half-destroyed object
}

uint64_t Ros2OdometrySource::queue_overflows() const {
  std::lock_guard<std::mutex> lock(mu_);
  return overflows_;
}

std::string Ros2OdometrySource::Describe() const {
  return "ROS 2 nav_msgs/Odometry on " + params_.topic + " (DDS topic " + dds_topic_ +
         "), child frame → IMU: " + params_.child_frame_to_imu;
}

lidar::PollStatus Ros2OdometrySource::Next(lidar::LidarPoseSample* out, int timeout_ms) {
  lidar::Ros2OdometryInput in;
  {
    std::unique_lock<std::mutex> lock(mu_);
    if (queue_.empty() &&
        !cv_.wait_for(lock, std::chrono::milliseconds(std::max(timeout_ms, 0)),
                      [this] { return !queue_.empty(); }))
      return lidar::PollStatus::kTimeout;
    in = std::move(queue_.front());
    queue_.pop_front();
  }
  ++stats_.inputs;
  const lidar::Ros2OdometryReject r = converter_.Convert(in, out);
  if (r != lidar::Ros2OdometryReject::kNone) {
    ++stats_.rejected[lidar::ToString(r)];
    stats_.last_error = std::string("nav_msgs/Odometry ") + in.frame_id + " -> " +
                        in.child_frame_id + ": " + lidar::ToString(r);
    return lidar::PollStatus::kRejected;
  }
  ++stats_.poses;
  return lidar::PollStatus::kPose;
}

}  // namespace roamer::lidar_bridge
