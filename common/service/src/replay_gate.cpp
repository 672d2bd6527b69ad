#include "roamer/service/replay_gate.h"

#include "roamer/core/time.h"

namespace roamer::service {

ReplayGate::ReplayGate(ReplayGateParams p, int64_t now_ns)
    : p_(p), start_ns_(now_ns), holding_(p.wait_for_subscribers_s > 0.0) {}

ReplayPhase ReplayGate::Poll(int64_t now_ns, size_t matched_readers) {
  if (!holding_) return ReplayPhase::kRun;
  if (matched_readers > 0 && matched_ns_ == 0) matched_ns_ = now_ns;
  const bool settled = matched_ns_ != 0 && now_ns - matched_ns_ >= kSettleNs;
  if (settled || now_ns - start_ns_ > SecondsToNs(p_.wait_for_subscribers_s)) {
    holding_ = false;
    return ReplayPhase::kStart;
  }
  return ReplayPhase::kHold;
}

void ReplayGate::End(int64_t now_ns, int exit_code) {
  if (ended_ns_ != 0) return;
  ended_ns_ = now_ns == 0 ? 1 : now_ns;
  exit_code_ = exit_code;
}

std::optional<int> ReplayGate::StopNow(int64_t now_ns) const {
  if (ended_ns_ == 0 || !p_.stop_at_end || now_ns - ended_ns_ <= kLingerAfterEndNs) return std::nullopt;
  return exit_code_;
}

}  // namespace roamer::service
