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
    case SensorHealth::kLate: return "late";
  }
  return "?";
}

SensorMonitor::SensorMonitor(std::string name, const SensorMonitorParams& p) : name_(std::move(name)), p_(p) {}

void SensorMonitor::Enter(SensorHealth s, int64_t now_ns, std::string reason) {
  reason_ = std::move(reason);
  if (s == state_) return;
  if (s == SensorHealth::kLate) ++late_count_;
  if (s == SensorHealth::kDropout) ++silent_count_;
  state_ = s;
  since_ns_ = now_ns;
  ++transitions_;
}

void SensorMonitor::OnMessage(int64_t now_ns, int64_t stamp_ns) {
  lag_s_ = (now_ns - stamp_ns) * 1e-9;
  const bool late = lag_s_ > p_.late_lag_s;
  const bool from_the_silence = state_ == SensorHealth::kDropout && stamp_ns <= now_ns && stamp_ns >= since_ns_ -
                                static_cast<int64_t>(p_.timeout_s * 1e9);
  last_stamp_ns_ = stamp_ns;
  if (!late) {
    OnMessage(now_ns);  // from LATE too: counts towards OK like RECOVERING
    return;
  }
  // Late: a sample, so not silent; counted for the rate; no progress towards OK.
  (void)CountArrival(now_ns);
  consecutive_ = 0;
  if (degraded_) return;
  if (from_the_silence) late_was_silence_ = true;
  else if (state_ != SensorHealth::kLate) late_was_silence_ = false;
  char buf[128];
  std::snprintf(buf, sizeof buf, "samples arrive %.3f s after their sample time (late > %.3f s)%s", lag_s_,
                p_.late_lag_s, late_was_silence_ ? ": the silence was lateness" : "");
  Enter(SensorHealth::kLate, now_ns, buf);
}

bool SensorMonitor::CountArrival(int64_t now_ns) {
  const int64_t timeout_ns = static_cast<int64_t>(p_.timeout_s * 1e9);
  const bool timely = last_msg_ns_ >= 0 && now_ns - last_msg_ns_ <= timeout_ns;
  last_msg_ns_ = now_ns;
  alive_ = true;
  ++window_count_;
  if (window_start_ns_ < 0) window_start_ns_ = now_ns;
  return timely;
}

void SensorMonitor::OnMessage(int64_t now_ns) {
  consecutive_ = CountArrival(now_ns) ? consecutive_ + 1 : 1;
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
    case SensorHealth::kLate:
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
  const int64_t silent_ns = static_cast<int64_t>(p_.silent_timeout_s * 1e9);
  const bool grace = state_ == SensorHealth::kLate || host_starved_;
  if (last_msg_ns_ >= 0 && now_ns - last_msg_ns_ > timeout_ns && state_ != SensorHealth::kDropout &&
      grace && now_ns - last_msg_ns_ <= silent_ns && !degraded_) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "no message for %.3f s, %s: silent after %.3f s", staleness_s_,
                  host_starved_ ? "host starved" : "samples were late", p_.silent_timeout_s);
    consecutive_ = 0;
    Enter(SensorHealth::kLate, now_ns, buf);
  } else if (last_msg_ns_ >= 0 && now_ns - last_msg_ns_ > timeout_ns && state_ != SensorHealth::kDropout &&
             !(grace && now_ns - last_msg_ns_ <= silent_ns)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "silent: no message for %.3f s (timeout %.3f s)", staleness_s_,
                  grace ? p_.silent_timeout_s : p_.timeout_s);
    consecutive_ = 0;
    Enter(SensorHealth::kDropout, now_ns, buf);
  } else if (state_ == SensorHealth::kDropout && last_msg_ns_ >= 0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "silent: no message for %.3f s", staleness_s_);
    reason_ = buf;
  }
  if (!alive_ && state_ != SensorHealth::kDropout) Enter(SensorHealth::kDropout, now_ns, "writer lost liveliness");
  return state_ != before;
}

}  // namespace roamer::supervision
