#include "node.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "roamer/core/time.h"
#include "roamer/service/log.h"
#include "roamer/transport/topics.h"

namespace roamer {

namespace {
// A state is due when its stamp is within this of the next period boundary: states come on the
// IMU's 2.5 ms grid, whose mapped stamps jitter by microseconds.
constexpr int64_t kDueToleranceNs = 1'000'000;

}  // namespace

Ros2StateMirrorNode::Ros2StateMirrorNode(service::Context& ctx) : ctx_(ctx) {
  p_ = LoadRos2Mirror(ctx.config());
  frames_ = {p_.world_frame_id, p_.body_frame_id};
  odom_period_ns_ = SecondsToNs(1.0 / p_.odometry_rate_hz);
  tf_period_ns_ = p_.tf_rate_hz > 0.0 ? SecondsToNs(1.0 / p_.tf_rate_hz) : 0;
  const ImuNoiseSpec& imu = ctx.vehicle().imu;
  omega_variance_radps2_ = imu.gyro_noise_density * imu.gyro_noise_density * imu.rate_hz;

  odom_writer_ = ctx.participant().CreateWriter<nav_msgs::msg::dds_::Odometry_PubSubType>(
      p_.odometry_dds_topic, transport::kRos2Writer);
  if (tf_period_ns_ > 0)
    tf_writer_ = ctx.participant().CreateWriter<tf2_msgs::msg::dds_::TFMessage_PubSubType>(
        p_.tf_dds_topic, transport::kRos2Writer);
  state_reader_ = ctx.participant().CreateReader<msg::StatePubSubType>(
      transport::kTopicState, transport::kStateReader,
      [this](const msg::State& s, const transport::SampleMeta&) { OnState(s); });
  service::LogInfo("mirroring " + std::string(transport::kTopicState) + " to " + p_.odometry_dds_topic + " (" +
                   std::to_string(p_.odometry_rate_hz) + " Hz, " + p_.world_frame_id + " -> " +
                   p_.body_frame_id + ")" +
                   (tf_writer_ ? " and " + p_.tf_dds_topic + " (" + std::to_string(p_.tf_rate_hz) + " Hz)"
                               : std::string(", no tf")));
}

Ros2StateMirrorNode::~Ros2StateMirrorNode() {
  if (state_reader_) state_reader_->Close();
}

void Ros2StateMirrorNode::OnState(const msg::State& s) {
  states_in_.fetch_add(1);
  in_rate_.Tick();
  const int64_t t = s.header().stamp_ns();
  // Due: the first state, one period after the last published one, or a stamp going back (a
  // restarted smoother): then start again from it.
  auto due = [t](bool have, int64_t last, int64_t period) {
    return !have || t < last || t - last >= period - kDueToleranceNs;
  };
  std::lock_guard<std::mutex> lock(mu_);
  if (due(have_odom_, last_odom_ns_, odom_period_ns_)) {
    if (!ros2_mirror::ToOdometry(s, frames_, omega_variance_radps2_, &odom_)) {
      unusable_.fetch_add(1);
      return;
    }
    have_odom_ = true;
    last_odom_ns_ = t;
    if (odom_writer_->Write(odom_)) {
      odom_out_.fetch_add(1);
      odom_rate_.Tick();
    } else {
      write_failed_.fetch_add(1);
    }
  }
  if (tf_writer_ && due(have_tf_, last_tf_ns_, tf_period_ns_)) {
    if (!ros2_mirror::ToTf(s, frames_, &tf_)) {
      unusable_.fetch_add(1);
      return;
    }
    have_tf_ = true;
    last_tf_ns_ = t;
    if (tf_writer_->Write(tf_)) {
      tf_out_.fetch_add(1);
    } else {
      write_failed_.fetch_add(1);
    }
  }
}

void Ros2StateMirrorNode::Spin() { std::this_thread::sleep_for(std::chrono::milliseconds(20)); }

void Ros2StateMirrorNode::UpdateHealth(int64_t now_ns) {
  service::HealthReport& h = ctx_.health();
  h.SetRate("state_in_hz", in_rate_.Sample(now_ns));
  h.SetRate("odometry_out_hz", odom_rate_.Sample(now_ns));
  h.Set("states_in", states_in_.load());
  h.Set("odometry_out", odom_out_.load());
  h.Set("tf_out", tf_out_.load());
  h.Set("dropped_unusable_state", unusable_.load());
  h.Set("write_failed", write_failed_.load());
  h.Set("odometry_matched_readers", static_cast<uint64_t>(std::max(0, odom_writer_->MatchedReaders())));
  h.SetRunning();
}

}  // namespace roamer
