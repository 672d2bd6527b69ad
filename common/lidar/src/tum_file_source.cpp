#include "roamer/lidar/tum_file_source.h"

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "roamer/core/time.h"

namespace roamer::lidar {

ReplayClock ReplayClock::System() {
  ReplayClock c;
  c.now_ns = [] {
    return static_cast<int64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::system_clock::now().time_since_epoch())
                                    .count());
  };
  c.sleep_ns = [](int64_t ns) {
    if (ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
  };
  return c;
}

Result<std::unique_ptr<TumFileSource>> TumFileSource::Open(const LidarFileSourceParams& params,
                                                           ReplayClock clock) {
  using R = Result<std::unique_ptr<TumFileSource>>;
  if (Status s = params.Validate(); !s) return R::Error(s.reason);
  std::unique_ptr<TumFileSource> src(new TumFileSource(params, std::move(clock)));
  if (!src->in_) return R::Error(params.path + ": cannot open");
  return R::Ok(std::move(src));
}

TumFileSource::TumFileSource(const LidarFileSourceParams& params, ReplayClock clock)
    : params_(params), clock_(std::move(clock)), in_(params.path) {}

std::string TumFileSource::Describe() const {
  std::string d = "tum file " + params_.path + ", " + ToString(params_.mode);
  if (params_.mode == ReplayMode::kRate) d += " x" + std::to_string(params_.rate_factor);
  if (params_.start_offset_s > 0.0) d += ", from +" + std::to_string(params_.start_offset_s) + " s";
  if (params_.output_latency_s > 0.0)
    d += ", latency " + std::to_string(params_.output_latency_s) + " s";
  return d;
}

int64_t TumFileSource::DueNs(int64_t stamp_ns) const {
  const double rate = params_.mode == ReplayMode::kRate ? params_.rate_factor : 1.0;
  const double since_s =
      NsToSeconds(stamp_ns - anchor_stamp_ns_.value_or(stamp_ns)) + params_.output_latency_s;
  return anchor_wall_ns_ + SecondsToNs(since_s / rate);
}

PollStatus TumFileSource::ReadLine(formats::TumPose* p) {
  std::string line;
  while (true) {
    if (!std::getline(in_, line)) {
      if (in_.bad()) {
        stats_.last_error = params_.path + ": read error";
        return PollStatus::kError;
      }
      return PollStatus::kEnd;
    }
    ++line_no_;
    bool is_data = false;
    const Status s = formats::ParseTumLine(line, p, &is_data, params_.quat_unit_tol);
    if (s.ok && !is_data) continue;  // blank or comment
    ++stats_.inputs;
    if (!s) {
      // Classify by the reasons roamer/formats/tum.h documents; everything else is "malformed".
      std::string reason = "malformed_line";
      if (s.reason.rfind("non-finite", 0) == 0) reason = "non_finite";
      if (s.reason.rfind("quaternion not unit", 0) == 0) reason = "non_unit_quaternion";
      if (s.reason.rfind("time beyond", 0) == 0) reason = "stamp_out_of_range";
      return Reject(reason, s.reason);
    }
    return PollStatus::kPose;
  }
}

PollStatus TumFileSource::Reject(const std::string& reason, const std::string& why) {
  ++stats_.rejected[reason];
  stats_.last_error = params_.path + ":" + std::to_string(line_no_) + ": " + why;
  return PollStatus::kRejected;
}

PollStatus TumFileSource::ReadNext() {
  // Stamps must increase. One pose is held back until the next one is read, so that when two
  // consecutive stamps disagree the history decides which one is wrong: if the newer line still
  // follows the last released pose, the held pose jumped ahead of its successor (e.g. a first
  // line stamped an hour in the future) and is rejected; otherwise the newer line went back.
  while (true) {
    formats::TumPose p;
    const PollStatus st = ReadLine(&p);
    if (st == PollStatus::kRejected || st == PollStatus::kError) return st;
    std::optional<formats::TumPose> release;
    if (st == PollStatus::kEnd) {
      if (!held_) {
        ended_ = true;
        return PollStatus::kEnd;
      }
      release = held_;
      held_.reset();
    } else if (!held_) {
      if (last_released_ns_ && p.stamp_ns <= *last_released_ns_)
        return Reject("non_monotonic_stamp", "stamp not after the previous pose's");
      held_ = p;
      continue;
    } else if (p.stamp_ns > held_->stamp_ns) {
      release = held_;
      held_ = p;
    } else if (p.stamp_ns == held_->stamp_ns) {
      return Reject("non_monotonic_stamp", "stamp repeats the previous pose's");
    } else if (!last_released_ns_ || p.stamp_ns > *last_released_ns_) {
      const int64_t ahead_ns = held_->stamp_ns - p.stamp_ns;
      held_ = p;
      --line_no_;  // the rejected pose is the previous data line
      const PollStatus r = Reject("stamp_ahead_of_successor",
                                  "stamp " + std::to_string(NsToSeconds(ahead_ns)) +
                                      " s after the next pose's (pose dropped)");
      ++line_no_;
      return r;
    } else {
      return Reject("non_monotonic_stamp", "stamp not after the previous pose's");
    }
    last_released_ns_ = release->stamp_ns;
    if (!first_stamp_ns_) first_stamp_ns_ = release->stamp_ns;
    if (release->stamp_ns < *first_stamp_ns_ + SecondsToNs(params_.start_offset_s)) continue;
    pending_ = release;
    return PollStatus::kPose;
  }
}

PollStatus TumFileSource::Next(LidarPoseSample* out, int timeout_ms) {
  if (ended_) return PollStatus::kEnd;
  if (!pending_) {
    const PollStatus st = ReadNext();
    if (st != PollStatus::kPose) return st;
  }
  if (params_.mode != ReplayMode::kAsFastAsPossible) {
    if (!anchor_stamp_ns_) {
      anchor_stamp_ns_ = pending_->stamp_ns;
      anchor_wall_ns_ =
          params_.start_at_unix_s > 0.0 ? SecondsToNs(params_.start_at_unix_s) : clock_.now_ns();
    }
    const int64_t wait_ns = DueNs(pending_->stamp_ns) - clock_.now_ns();
    const int64_t timeout_ns = static_cast<int64_t>(std::max(timeout_ms, 0)) * 1'000'000;
    if (wait_ns > timeout_ns) {
      clock_.sleep_ns(timeout_ns);
      return PollStatus::kTimeout;
    }
    clock_.sleep_ns(wait_ns);
  }
  LidarPoseSample s;
  s.stamp_ns = pending_->stamp_ns;
  s.seq = seq_++;
  s.has_seq = false;  // a line counter is no upstream sequence: never a "sequence restart"
  s.p_odom_lidar_m = pending_->pose.p;
  s.q_odom_lidar = Quat(pending_->pose.R);
  s.quality = 1.0f;
  *out = s;
  pending_.reset();
  ++stats_.poses;
  return PollStatus::kPose;
}

}  // namespace roamer::lidar
