#include "roamer/supervision/sensor_monitor.h"

#include <cstdio>

namespace roamer::supervision {

const char* ToString(SensorHealth h) {
  switch (h) {
    case SensorHealth::kOk: return "ok";
    case SensorHealth::kDegraded: return "degraded";
    case SensorHealth::kDropout: return "dropout";
    case SensorHealth::kRecovering: return "recovering";
    case SensorHealth::kUnknown: return "unknown";
  }
  return "?";
}

Status SensorMonitorParams::Validate() const {
  if (!(timeout_s > 0.0 && timeout_s < 60.0)) return Status::Error("timeout_s must be in (0, 60)");
  if (recover_count < 1) return Status::Error("recover_count must be >= 1");
  if (!(rate_window_s > 0.0)) return Status::Error("rate_window_s must be > 0");
  return Status::Ok();
}

SensorMonitor::SensorMonitor(std::string name, const SensorMonitorParams& p) : name_(std::move(name)), p_(p) {}

void SensorMonitor::Enter(SensorHealth s, int64_t now_ns, std::string reason) {
  reason_ = std::move(reason);
  if (s == state_) return;
  state_ = s;
  since_ns_ = now_ns;
  ++transitions_;
}

void SensorMonitor::OnMessage(int64_t now_ns) {
  const int64_t timeout_ns = static_cast<int64_t>(p_.timeout_s * 1e9);
  const bool timely = last_msg_ns_ >= 0 && now_ns - last_msg_ns_ <= timeout_ns;
  last_msg_ns_ = now_ns;
  alive_ = true;
  ++window_count_;
  if (window_start_ns_ < 0) window_start_ns_ = now_ns;
  consecutive_ = timely ? consecutive_ + 1 : 1;
  if (degraded_) return;  // content says wrong: stays DEGRADED until cleared
  switch (state_) {
    case SensorHealth::kUnknown:
      Enter(consecutive_ >= p_.recover_count ? SensorHealth::kOk : SensorHealth::kRecovering, now_ns,
            "first messages");
      break;
    case SensorHealth::kDropout:
      Enter(SensorHealth::kRecovering, now_ns, "messages again");
      break;
    case SensorHealth::kRecovering:
      if (consecutive_ >= p_.recover_count) Enter(SensorHealth::kOk, now_ns, "");
      break;
    default:
      break;
  }
}

void SensorMonitor::OnLiveliness(bool alive, int64_t now_ns) {
  alive_ = alive;
  if (!alive && state_ != SensorHealth::kDropout) {
    consecutive_ = 0;
    Enter(SensorHealth::kDropout, now_ns, "writer lost liveliness");
  }
}

void SensorMonitor::SetDegraded(bool degraded, const std::string& reason, int64_t now_ns) {
  if (degraded && !degraded_) {
    degraded_ = true;
    if (state_ != SensorHealth::kDropout) Enter(SensorHealth::kDegraded, now_ns, reason);
  } else if (!degraded && degraded_) {
    degraded_ = false;
    consecutive_ = 0;
    if (state_ == SensorHealth::kDegraded) Enter(SensorHealth::kRecovering, now_ns, "consistent again");
  } else if (degraded && state_ == SensorHealth::kDegraded) {
    reason_ = reason;
  }
}

bool SensorMonitor::Tick(int64_t now_ns) {
  const SensorHealth before = state_;
  const int64_t timeout_ns = static_cast<int64_t>(p_.timeout_s * 1e9);
  staleness_s_ = last_msg_ns_ < 0 ? -1.0 : (now_ns - last_msg_ns_) * 1e-9;
  if (window_start_ns_ >= 0 && now_ns - window_start_ns_ >= static_cast<int64_t>(p_.rate_window_s * 1e9)) {
    rate_hz_ = window_count_ / ((now_ns - window_start_ns_) * 1e-9);
    window_count_ = 0;
    window_start_ns_ = now_ns;
  }
  if (last_msg_ns_ >= 0 && now_ns - last_msg_ns_ > timeout_ns && state_ != SensorHealth::kDropout) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "no message for %.3f s (timeout %.3f s)", staleness_s_, p_.timeout_s);
    consecutive_ = 0;
    Enter(SensorHealth::kDropout, now_ns, buf);
  } else if (state_ == SensorHealth::kDropout && last_msg_ns_ >= 0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "no message for %.3f s", staleness_s_);
    reason_ = buf;
  }
  if (!alive_ && state_ != SensorHealth::kDropout) Enter(SensorHealth::kDropout, now_ns, "writer lost liveliness");
  return state_ != before;
}

}  // namespace roamer::supervision
