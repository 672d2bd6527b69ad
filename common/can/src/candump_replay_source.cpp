#include "roamer/can/candump_replay_source.h"

#include "roamer/can/param_tables.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "roamer/can/candump.h"
#include "roamer/core/time.h"

namespace roamer::can {

Status CandumpReplayParams::Validate() const {
  if (path.empty()) return Status::Error("path: is empty");
  return CheckRanges(CandumpReplayParamTable(), *this);
}

CandumpReplaySource::CandumpReplaySource(CandumpReplayParams p) : p_(std::move(p)) {}

Status CandumpReplaySource::Open() {
  in_.open(p_.path);
  if (!in_) return Status::Error("cannot open candump log '" + p_.path + "'");
  open_ = true;
  return Status::Ok();
}

bool CandumpReplaySource::NextFrame() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_no_;
    bool blank = true;
    for (char c : line) {
      if (c != ' ' && c != '\t' && c != '\r') {
        blank = false;
        break;
      }
    }
    if (blank) continue;
    TimedFrame f;
    const Status st = ParseCandumpLine(line, &f);
    if (!st) {
      ++counters_.parse_errors;
      if (counters_.parse_errors <= p_.max_reported_errors) {
        messages_.push_back(p_.path + ":" + std::to_string(line_no_) + ": " + st.reason);
      } else if (counters_.parse_errors == p_.max_reported_errors + 1) {
        messages_.push_back(p_.path + ": further parse errors are counted, not reported");
      }
      continue;
    }
    if (!have_first_) {
      have_first_ = true;
      first_log_ns_ = f.stamp_ns;
      last_log_ns_ = f.stamp_ns;
    }
    if (f.stamp_ns < last_log_ns_) ++counters_.out_of_order_stamps;
    last_log_ns_ = std::max(last_log_ns_, f.stamp_ns);
    if (!started_ && f.stamp_ns < first_log_ns_ + static_cast<int64_t>(p_.start_offset_s * 1e9)) {
      continue;  // before the requested start
    }
    if (started_ && p_.duration_s > 0.0 &&
        f.stamp_ns >= start_log_ns_ + static_cast<int64_t>(p_.duration_s * 1e9)) {
      break;  // the requested stretch is done
    }
    pending_ = std::move(f);
    return true;
  }
  eof_ = true;
  return false;
}

ReadResult CandumpReplaySource::Read(std::vector<TimedFrame>* out, int timeout_ms) {
  if (!open_) {
    const Status st = Open();
    if (!st) return {ReadOutcome::kFatal, st.reason};
  }
  const int64_t deadline = MonotonicNowNs() + static_cast<int64_t>(timeout_ms) * 1'000'000LL;
  const size_t before = out->size();
  // Bounded batch, so a fast replay still returns to the caller's stop check regularly.
  constexpr size_t kMaxBatch = 4096;
  while (out->size() - before < kMaxBatch) {
    if (!have_pending_) {
      if (eof_ || !NextFrame()) break;
      have_pending_ = true;
    }
    if (!started_) {
      started_ = true;
      start_log_ns_ = pending_.stamp_ns;
      start_mono_ns_ = MonotonicNowNs();
      if (p_.start_at_unix_s > 0.0) {
        // Anchor: log time first + offset is due at start_at_unix_s (host realtime clock).
        start_log_ns_ = first_log_ns_ + static_cast<int64_t>(p_.start_offset_s * 1e9);
        start_mono_ns_ += static_cast<int64_t>(p_.start_at_unix_s * 1e9) - RealtimeNowNs();
      }
      if (p_.restamp_to_now) restamp_shift_ns_ = RealtimeNowNs() - start_log_ns_;
    }
    if (p_.rate_factor > 0.0) {
      // Due time on the monotonic clock; a stamp that went backwards is due at once.
      const double log_elapsed_s =
          std::max<int64_t>(0, pending_.stamp_ns - start_log_ns_) * 1e-9 / p_.rate_factor;
      const int64_t due = start_mono_ns_ + static_cast<int64_t>(log_elapsed_s * 1e9);
      const int64_t now = MonotonicNowNs();
      if (due > now) {
        if (out->size() > before) break;  // hand over what is due first
        if (due > deadline) {
          std::this_thread::sleep_for(
              std::chrono::nanoseconds(std::max<int64_t>(0, deadline - now)));
          return {ReadOutcome::kTimeout, ""};
        }
        std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
      }
    }
    pending_.stamp_ns += restamp_shift_ns_;
    if (pending_.frame.error) CountErrorFrame(pending_.frame, &counters_);
    ++counters_.frames;
    out->push_back(std::move(pending_));
    have_pending_ = false;
  }
  if (out->size() > before) return {ReadOutcome::kFrames, ""};
  if (eof_ && !have_pending_) return {ReadOutcome::kEndOfStream, ""};
  return {ReadOutcome::kTimeout, ""};
}

std::vector<std::string> CandumpReplaySource::TakeMessages() {
  std::vector<std::string> m;
  m.swap(messages_);
  return m;
}

std::string CandumpReplaySource::Describe() const {
  std::string pace = p_.rate_factor > 0.0 ? (std::to_string(p_.rate_factor) + "x real time")
                                          : std::string("as fast as possible");
  return "candump replay " + p_.path + " (" + pace + ", from +" +
         std::to_string(p_.start_offset_s) + " s" +
         (p_.restamp_to_now ? ", restamped to now" : "") + ")";
}

}  // namespace roamer::can
