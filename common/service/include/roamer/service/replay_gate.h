#pragma once
// ReplayGate: when a service replaying a finite source (a file, a log) starts publishing, and when
// it stops after the end. One policy for every replaying node:
//  - start: with wait_for_subscribers_s > 0, hold until a reader has matched and kSettleNs has
//    passed since, or until wait_for_subscribers_s is over. The writer seeing a match does not
//    mean the reader has matched the writer yet: without the settle the first samples can fall
//    out of the writer's KEEP_LAST history before the reader asks for them (roamer_mcap replay
//    settles the same way).
//  - end: with stop_at_end, the service stops kLingerAfterEndNs after the source ended, so that
//    reliable readers still get the tail; the exit code is the one given at End().
// Pure logic on host times and a matched-reader count (no DDS, no clock of its own): testable.
#include <cstddef>
#include <cstdint>
#include <optional>

namespace roamer::service {

struct ReplayGateParams {
  double wait_for_subscribers_s = 0.0;  ///< hold the start at most this long for a reader [s]; 0: no hold
  bool stop_at_end = true;              ///< stop the service after the source ended
};

enum class ReplayPhase : uint8_t {
  kHold,   ///< waiting for a reader: publish nothing yet
  kStart,  ///< the one call on which the hold ended (log it), then kRun
  kRun,
};

class ReplayGate {
 public:
  static constexpr int64_t kSettleNs = 500'000'000;
  static constexpr int64_t kLingerAfterEndNs = 1'000'000'000;

  ReplayGate() = default;
  ReplayGate(ReplayGateParams p, int64_t now_ns);

  /// Before publishing: kHold while the start is held (see above).
  ReplayPhase Poll(int64_t now_ns, size_t matched_readers);
  bool holding() const { return holding_; }

  /// The source ended (first call counts); `exit_code` is the service's exit code at the stop.
  void End(int64_t now_ns, int exit_code = 0);
  bool ended() const { return ended_ns_ != 0; }
  bool stop_at_end() const { return p_.stop_at_end; }
  /// After End(): the exit code once the linger is over and stop_at_end holds; otherwise nullopt.
  std::optional<int> StopNow(int64_t now_ns) const;

 private:
  ReplayGateParams p_;
  int64_t start_ns_ = 0;
  int64_t matched_ns_ = 0;  // host time a reader first matched (0 = not yet)
  int64_t ended_ns_ = 0;    // host time the source ended (0 = not yet)
  int exit_code_ = 0;
  bool holding_ = false;
};

}  // namespace roamer::service
