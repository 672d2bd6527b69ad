#include "node.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "converter.h"
#include "roamer/can/candump_replay_source.h"
#include "roamer/can/socketcan_source.h"
#include "roamer/core/time.h"
#include "roamer/service/log.h"
#include "roamer/transport/topics.h"

namespace roamer {
namespace {

// No sample for this long while the source runs: degraded.
constexpr int64_t kSilentNs = 200'000'000;
// Messages held between the ROS 2 callback and Spin(): 2.5 s at 400 Hz.
constexpr size_t kRos2QueueDepth = 1000;

}  // namespace

void ImuCanReaderNode::CheckAgainstVehicle(const can::XsensCanConfig& x, const ImuNoiseSpec& imu) {
  // vehicle.yaml describes the same sensor for the simulator and the estimator's noise model: a
  // different rate or scale there means one of the two files is wrong.
  auto differs = [](double a, double b) {
    return std::abs(a - b) > 1e-9 * std::max(1.0, std::abs(b));
  };
  if (differs(x.output_rate_hz, imu.rate_hz)) {
    throw std::runtime_error("xsens.output_rate_hz " + std::to_string(x.output_rate_hz) +
                             " differs from vehicle imu.rate_hz " + std::to_string(imu.rate_hz));
  }
  if (differs(x.accel_lsb_mps2, imu.accel_lsb_mps2) ||
      differs(x.gyro_lsb_radps, imu.gyro_lsb_radps)) {
    throw std::runtime_error("xsens accel_lsb_mps2/gyro_lsb_radps differ from vehicle imu scales");
  }
}

ImuCanReaderNode::ImuCanReaderNode(service::Context& ctx) : ctx_(ctx) {
  params_ = config::LoadImuCanReader(ctx.config());
  CheckAgainstVehicle(params_.xsens, ctx.vehicle().imu);
  if (params_.source == config::ImuSource::kRos2Imu) {
    auto topic = transport::Ros2DdsTopic(params_.ros2_topic);
    if (!topic) throw std::runtime_error("ros2.topic: " + topic.reason);
    ros2_pipeline_ = std::make_unique<can::Ros2ImuPipeline>(params_.ros2);
    writer_ = ctx.participant().CreateWriter<msg::ImuPubSubType>(transport::kTopicImu,
                                                                 transport::kImuWriter);
    ros2_reader_ = ctx.participant().CreateReader<sensor_msgs::msg::dds_::Imu_PubSubType>(
        *topic, transport::kRos2Reader,
        [this](const sensor_msgs::msg::dds_::Imu_& m, const transport::SampleMeta& meta) {
          can::Ros2ImuInput in = imu_can_reader::FromRos2(m, meta.reception_ns);
          {
            std::lock_guard<std::mutex> lock(ros2_mu_);
            if (ros2_queue_.size() >= kRos2QueueDepth) {
              ros2_queue_.pop_front();
              ++ros2_queue_overflows_;
            }
            ros2_queue_.push_back(std::move(in));
          }
          ros2_cv_.notify_one();
        });
    start_ns_ = transport::HostNowNs();
    service::LogInfo("source: ROS 2 sensor_msgs/Imu on " + params_.ros2_topic + " (DDS topic " +
                     *topic + "), stamps " + can::ToString(params_.ros2.stamp) +
                     "; publishing on " + transport::kTopicImu);
    return;
  }
  if (params_.source == config::ImuSource::kSocketCan) {
    auto s = std::make_unique<can::SocketCanSource>(params_.socketcan);
    // Open now so a kernel without AF_CAN fails the start-up with its reason; a missing or
    // down interface is retried by the source.
    const Status st = s->Open();
    if (!st) {
      if (st.reason.find("EAFNOSUPPORT") != std::string::npos) throw std::runtime_error(st.reason);
      service::LogWarn(st.reason + "; retrying");
    }
    source_ = std::move(s);
  } else {
    auto s = std::make_unique<can::CandumpReplaySource>(params_.candump);
    if (Status st = s->Open(); !st) throw std::runtime_error(st.reason);
    source_ = std::move(s);
    gate_ = service::ReplayGate({params_.wait_for_subscribers_s, params_.stop_at_end}, transport::HostNowNs());
  }
  pipeline_ = std::make_unique<can::XsensImuPipeline>(params_.xsens, params_.clock, ctx.vehicle().imu);
  writer_ = ctx.participant().CreateWriter<msg::ImuPubSubType>(transport::kTopicImu,
                                                               transport::kImuWriter);
  start_ns_ = transport::HostNowNs();
  service::LogInfo("source: " + source_->Describe() + "; publishing on " + transport::kTopicImu +
                   " with QoS profile " + transport::kImuWriter);
}

void ImuCanReaderNode::LogSourceMessages() {
  for (const std::string& m : source_->TakeMessages()) service::LogWarn(m);
}

void ImuCanReaderNode::Publish() {
  for (const can::ImuOutput& o : out_) {
    msg::Imu m = imu_can_reader::ToMsg(o, out_seq_++);
    if (writer_->Write(m)) {
      output_rate_.Tick();
    } else {
      ++write_failed_;
    }
  }
}

void ImuCanReaderNode::SpinRos2() {
  std::deque<can::Ros2ImuInput> batch;
  {
    std::unique_lock<std::mutex> lock(ros2_mu_);
    ros2_cv_.wait_for(lock, std::chrono::milliseconds(20), [this] { return !ros2_queue_.empty(); });
    batch.swap(ros2_queue_);
  }
  ros2_rate_.Tick(batch.size());
  out_.clear();
  for (const can::Ros2ImuInput& in : batch) ros2_pipeline_->Push(in, &out_);
  Publish();
  if (!out_.empty()) last_output_ns_ = transport::HostNowNs();
  if (ros2_pipeline_->clock_state() != logged_state_) {
    logged_state_ = ros2_pipeline_->clock_state();
    if (logged_state_ == can::ClockState::kRejected) {
      service::LogError("configuration contradicts the data, not publishing: " +
                        ros2_pipeline_->clock_reason());
    } else {
      service::LogInfo(std::string("IMU stamps ") + can::ToString(logged_state_));
    }
  }
}

void ImuCanReaderNode::Spin() {
  if (ros2_pipeline_) {
    SpinRos2();
    return;
  }
  const int64_t now = transport::HostNowNs();
  // A replay would otherwise start before discovery and its first samples would go nowhere.
  const service::ReplayPhase phase = gate_.Poll(now, writer_->MatchedReaders());
  if (phase == service::ReplayPhase::kStart) {
    service::LogInfo("replay starts, " + std::to_string(writer_->MatchedReaders()) + " reader(s) matched");
  }
  if (phase == service::ReplayPhase::kHold || gate_.ended()) {
    if (const auto code = gate_.StopNow(now)) ctx_.RequestStop(*code);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return;
  }
  frames_.clear();
  const can::ReadResult r = source_->Read(&frames_, 20);
  LogSourceMessages();
  if (r.outcome == can::ReadOutcome::kFatal) throw std::runtime_error("CAN source: " + r.reason);
  frame_rate_.Tick(frames_.size());
  out_.clear();
  for (const can::TimedFrame& f : frames_) pipeline_->Push(f, &out_);
  Publish();
  if (!out_.empty()) last_output_ns_ = now;
  if (pipeline_->clock_state() != logged_state_) {
    logged_state_ = pipeline_->clock_state();
    if (logged_state_ == can::ClockState::kRejected) {
      service::LogError("configuration contradicts the data, not publishing: " +
                        pipeline_->clock_reason());
    } else {
      service::LogInfo(std::string("sensor clock ") + can::ToString(logged_state_));
    }
  }
  if (pipeline_->clock_counters().resets != logged_resets_) {
    logged_resets_ = pipeline_->clock_counters().resets;
    service::LogWarn("sensor clock reset (sensor restart?), total " +
                     std::to_string(logged_resets_));
  }
  if (r.outcome == can::ReadOutcome::kEndOfStream) {
    pipeline_->Flush();
    // A replay that could not publish because the config contradicts the data is a failure.
    gate_.End(transport::HostNowNs(), pipeline_->clock_state() == can::ClockState::kRejected ? 2 : 0);
    const auto& c = pipeline_->counters();
    service::LogInfo("end of the CAN log: " + std::to_string(source_->counters().frames) +
                     " frames, " + std::to_string(c.published) + " samples published, " +
                     std::to_string(source_->counters().parse_errors) + " bad lines");
  }
}

void ImuCanReaderNode::UpdateRos2Health(int64_t now_ns) {
  service::HealthReport& h = ctx_.health();
  h.SetRate("ros2_in_hz", ros2_rate_.Sample(now_ns));
  h.SetRate("imu_out_hz", output_rate_.Sample(now_ns));
  const can::Ros2ImuCounters& c = ros2_pipeline_->counters();
  h.Set("ros2_messages", c.messages);
  h.Set("samples_published", c.published);
  h.Set("dropped_bad_stamp", c.dropped_bad_stamp);
  h.Set("dropped_not_provided", c.dropped_not_provided);
  h.Set("dropped_nonfinite", c.dropped_nonfinite);
  h.Set("dropped_frame_mismatch", c.dropped_frame_mismatch);
  h.Set("dropped_future", c.dropped_future);
  h.Set("dropped_out_of_order", c.dropped_out_of_order);
  h.Set("dropped_config_rejected", c.dropped_rejected);
  h.Set("dropped_clock_reset", c.dropped_clock_reset);
  h.Set("clock_resets", ros2_pipeline_->clock_counters().resets);
  h.Set("clock_check_failures", ros2_pipeline_->clock_counters().check_failures);
  h.Set("write_failed", write_failed_);
  {
    std::lock_guard<std::mutex> lock(ros2_mu_);
    h.Set("ros2_queue_overflows", ros2_queue_overflows_);
  }
  const int64_t silent_ns = now_ns - (last_output_ns_ ? last_output_ns_ : start_ns_);
  if (ros2_pipeline_->clock_state() == can::ClockState::kRejected) {
    h.SetDegraded("config contradicts data: " + ros2_pipeline_->clock_reason().substr(0, 100));
  } else if (silent_ns > kSilentNs) {
    h.SetDegraded("no IMU samples for " + std::to_string(NsToSeconds(silent_ns)) + " s");
  } else {
    h.SetRunning();
  }
}

void ImuCanReaderNode::UpdateHealth(int64_t now_ns) {
  if (ros2_pipeline_) {
    UpdateRos2Health(now_ns);
    return;
  }
  service::HealthReport& h = ctx_.health();
  h.SetRate("can_frames_hz", frame_rate_.Sample(now_ns));
  h.SetRate("imu_out_hz", output_rate_.Sample(now_ns));
  const can::SourceCounters& s = source_->counters();
  h.Set("rx_frames", s.frames);
  h.Set("error_frames", s.error_frames);
  h.Set("bus_off", s.bus_off);
  h.Set("controller_problems", s.controller_problems);
  h.Set("protocol_violations", s.protocol_violations);
  h.Set("kernel_drops", s.kernel_drops);
  h.Set("interface_down", s.interface_down);
  h.Set("reconnects", s.reconnects);
  h.Set("parse_errors", s.parse_errors);
  const can::XsensCounters& a = pipeline_->assembler_counters();
  h.Set("samples_complete", a.samples);
  h.Set("dropped_unknown_id", a.unknown_id);
  h.Set("dropped_wrong_dlc", a.wrong_dlc);
  h.Set("dropped_duplicate_frames", a.duplicate_frames);
  h.Set("dropped_conflicting_frames", a.conflicting_frames);
  h.Set("dropped_orphan_frames", a.orphan_frames);
  h.Set("dropped_incomplete_samples", a.incomplete_samples);
  h.Set("dropped_conflicted_samples", a.conflicted_samples);
  h.Set("dropped_duplicate_groups", a.duplicate_groups);
  h.Set("lost_groups", a.lost_groups);
  h.Set("group_counter_restarts", a.counter_restarts);
  const can::ClockCounters& c = pipeline_->clock_counters();
  h.Set("clock_resets", c.resets);
  h.Set("clock_check_failures", c.check_failures);
  const can::ImuPipelineCounters& p = pipeline_->counters();
  h.Set("samples_published", p.published);
  h.Set("dropped_config_rejected", p.dropped_rejected);
  h.Set("dropped_clock_reset", p.dropped_clock_reset);
  h.Set("dropped_out_of_order", p.dropped_out_of_order);
  h.Set("flagged_clipped", p.flagged_clipped);
  h.Set("write_failed", write_failed_);
  h.Set("clock_drift_ppb",
        static_cast<uint64_t>(std::llround(std::abs(pipeline_->drift_ppm()) * 1e3)));
  if (pipeline_->clock_state() == can::ClockState::kRejected) {
    h.SetDegraded("config contradicts data: " + pipeline_->clock_reason().substr(0, 100));
  } else if (gate_.ended()) {
    h.SetRunning("replay finished");
  } else if (s.bus_off > 0 && now_ns - last_output_ns_ > kSilentNs) {
    h.SetDegraded("CAN bus-off, no IMU samples");
  } else if (now_ns - (last_output_ns_ ? last_output_ns_ : start_ns_) > kSilentNs &&
             !gate_.holding()) {
    h.SetDegraded(
        "no IMU samples for " +
        std::to_string(NsToSeconds(now_ns - (last_output_ns_ ? last_output_ns_ : start_ns_))) +
        " s");
  } else {
    h.SetRunning();
  }
}

}  // namespace roamer
