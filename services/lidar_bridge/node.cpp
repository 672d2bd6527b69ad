#include "node.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "converter.h"
#include "ros2_odometry_source.h"
#include "roamer/core/time.h"
#include "roamer/lidar/udp_source.h"
#include "roamer/service/log.h"
#include "roamer/transport/topics.h"

namespace roamer {

namespace {
}  // namespace

LidarBridgeNode::LidarBridgeNode(service::Context& ctx) : ctx_(ctx) {
  params_ = config::LoadLidarBridge(ctx.config(), ctx.vehicle(), config::DirOf(ctx.config_path()));
  // Chain ids must differ across restarts of this process (README "Chains"): seed them from the
  // host clock in milliseconds; each reset adds 1.
  params_.chain.first_chain_id = static_cast<uint32_t>(transport::HostNowNs() / 1'000'000);
  if (params_.source.type == lidar::LidarSourceType::kRos2Odometry) {
    auto ros2 = std::make_unique<lidar_bridge::Ros2OdometrySource>(ctx.participant(),
                                                                   params_.source.ros2);
    ros2_source_ = ros2.get();
    source_ = std::move(ros2);
  } else {
    auto src = lidar::OpenPoseSource(params_.source);
    if (!src) throw std::runtime_error("LiDAR pose source: " + src.reason);
    source_ = std::move(*src);
  }
  chain_ = std::make_unique<lidar::LidarOdometryChain>(params_.chain);
  writer_ = ctx.participant().CreateWriter<msg::LidarOdometryPubSubType>(
      transport::kTopicLidarOdometry, transport::kLidarWriter);
  start_ns_ = transport::HostNowNs();
  gate_ = service::ReplayGate({params_.wait_for_subscribers_s, params_.stop_at_end}, start_ns_);
  service::LogInfo(
      "source: " + source_->Describe() + "; covariance " +
      lidar::ToString(params_.chain.covariance_mode) +
      (params_.chain.withhold_enabled
           ? "; withholding factors " + std::to_string(params_.chain.withhold_start_s) + "-" +
                 std::to_string(params_.chain.withhold_end_s) + " s after the first pose"
           : "") +
      "; first chain id " + std::to_string(params_.chain.first_chain_id));
}

void LidarBridgeNode::Handle(const lidar::LidarPoseSample& pose) {
  const lidar::ChainStep st = chain_->Push(pose);
  if (st.rejected != lidar::PoseRejectReason::kNone) {
    service::Log(service::LogLevel::kDebug,
                 std::string("pose rejected: ") + lidar::ToString(st.rejected));
  }
  if (st.chain_started && *st.chain_started != lidar::ChainStartReason::kFirstPose) {
    service::LogInfo(std::string("new chain ") + std::to_string(chain_->chain_id()) + ": " +
                     lidar::ToString(*st.chain_started));
  }
  if (!st.factor) return;
  msg::LidarOdometry m = lidar_bridge::ToMsg(*st.factor, out_seq_++);
  if (writer_->Write(m)) {
    output_rate_.Tick();
  } else {
    ++write_failed_;
  }
}

void LidarBridgeNode::Spin() {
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
  // Spin must return within ~50 ms (watchdog): wait at most 20 ms for the first pose, then take
  // whatever is due immediately, bounded in count.
  for (int n = 0; n < 500; ++n) {
    lidar::LidarPoseSample pose;
    const lidar::PollStatus st = source_->Next(&pose, n == 0 ? 20 : 0);
    if (st == lidar::PollStatus::kTimeout) break;
    if (st == lidar::PollStatus::kEnd) {
      const lidar::SourceStats& ss = source_->stats();
      std::string rejected;
      for (const auto& [reason, n] : ss.rejected) rejected += ", " + std::to_string(n) + " " + reason;
      service::LogInfo("end of the pose file: " + std::to_string(ss.poses) + " poses, " +
                       std::to_string(chain_->counters().factors) + " factors, " +
                       std::to_string(ss.rejected_total()) + " lines rejected" + rejected);
      // A file that is mostly unusable is a failed replay, not a short one: exit 2 at the end.
      int end_exit_code = 0;
      if (ss.rejected_total() > ss.poses) {
        service::LogError("the pose file is mostly unusable: " + std::to_string(ss.rejected_total()) +
                          " of " + std::to_string(ss.inputs) + " data lines rejected (last: " +
                          ss.last_error + ")");
        end_exit_code = 2;
      }
      gate_.End(transport::HostNowNs(), end_exit_code);
      break;
    }
    if (st == lidar::PollStatus::kError)
      throw std::runtime_error("LiDAR pose source: " + source_->stats().last_error);
    if (st == lidar::PollStatus::kRejected) {
      const std::string& e = source_->stats().last_error;
      if (e != last_logged_error_) service::LogWarn("input rejected: " + e);
      last_logged_error_ = e;
      continue;
    }
    input_rate_.Tick();
    last_input_ns_ = transport::HostNowNs();
    Handle(pose);
  }
}

void LidarBridgeNode::UpdateHealth(int64_t now_ns) {
  service::HealthReport& h = ctx_.health();
  h.SetRate("input_hz", input_rate_.Sample(now_ns));
  h.SetRate("output_hz", output_rate_.Sample(now_ns));
  const lidar::ChainCounters& c = chain_->counters();
  h.Set("readers_matched", static_cast<uint64_t>(std::max(0, writer_->MatchedReaders())));
  h.Set("poses_in", c.poses_in);
  h.Set("factors_out", c.factors);
  h.Set("withheld", c.withheld);
  h.Set("resets", c.resets());
  h.Set("chain_id", chain_->chain_id());
  h.Set("sequence_gaps", c.sequence_gaps);
  h.Set("covariance_fallback", c.covariance_fallback);
  h.Set("write_failed", write_failed_);
  h.Set("rejected_total", c.rejected_total() + source_->stats().rejected_total());
  for (size_t r = 1; r < c.rejected.size(); ++r)
    h.Set(std::string("rejected_") + lidar::ToString(static_cast<lidar::PoseRejectReason>(r)),
          c.rejected[r]);
  for (size_t r = 1; r < c.chain_starts.size(); ++r)
    h.Set(std::string("chain_start_") + lidar::ToString(static_cast<lidar::ChainStartReason>(r)),
          c.chain_starts[r]);
  for (const auto& [reason, n] : source_->stats().rejected) h.Set("input_rejected_" + reason, n);
  if (ros2_source_) {
    h.Set("ros2_messages", ros2_source_->converter_counters().messages);
    h.Set("ros2_frame_changes", ros2_source_->converter_counters().frame_changes);
    h.Set("ros2_without_covariance", ros2_source_->converter_counters().without_covariance);
    h.Set("ros2_queue_overflows", ros2_source_->queue_overflows());
    h.Set("ros2_matched_writers", static_cast<uint64_t>(std::max(0, ros2_source_->matched_writers())));
  }
  // Degraded when the odometry has been silent for longer than a gap the chain would break on.
  const int64_t silent_ns = now_ns - (last_input_ns_ ? last_input_ns_ : start_ns_);
  if (gate_.ended()) {
    h.SetRunning("replay finished");
  } else if (silent_ns > SecondsToNs(params_.chain.max_gap_s)) {
    h.SetDegraded("no LiDAR odometry input for " + std::to_string(NsToSeconds(silent_ns)) + " s");
  } else {
    h.SetRunning();
  }
}

}  // namespace roamer
