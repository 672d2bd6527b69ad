#include "roamer/can/ros2_imu_pipeline.h"

#include "roamer/can/param_tables.h"

#include <cassert>
#include <cmath>

#include "roamer/core/ros_conventions.h"

namespace roamer::can {

namespace {
constexpr double kMicrosecond = 1e-6;  // tick of the mapped header stamp [s]
}  // namespace

const char* ToString(Ros2ImuStamp s) { return EnumName(s); }

Status Ros2ImuParams::Validate() const {
  if (Status s = CheckRanges(Ros2ImuParamTable(), *this); !s) return Status::Error("ros2." + s.reason);
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0 || rate_hz > 10000.0)
    return Status::Error("rate_hz: must be in (0, 10000]");
  if (Status s = clock.Validate(); !s) return Status::Error("clock." + s.reason);
  return Status::Ok();
}

Ros2ImuPipeline::Ros2ImuPipeline(const Ros2ImuParams& params)
    : params_(params), clock_(params.clock, kMicrosecond, 1.0 / params.rate_hz) {
  assert(params_.Validate().ok);
}

ClockState Ros2ImuPipeline::clock_state() const {
  return params_.stamp == Ros2ImuStamp::kMapped ? clock_.state() : ClockState::kTracking;
}

void Ros2ImuPipeline::Release(ImuOutput o, std::vector<ImuOutput>* out) {
  if (params_.stamp == Ros2ImuStamp::kMapped) o.imu.stamp_ns = clock_.Map(o.sample_time_ticks);
  // Preintegration needs strictly increasing stamps: duplicates and late messages go.
  if (have_last_stamp_ && o.imu.stamp_ns <= last_stamp_ns_) {
    ++counters_.dropped_out_of_order;
    return;
  }
  have_last_stamp_ = true;
  last_stamp_ns_ = o.imu.stamp_ns;
  o.imu.seq = seq_++;
  ++counters_.published;
  out->push_back(o);
}

void Ros2ImuPipeline::Push(const Ros2ImuInput& in, std::vector<ImuOutput>* out) {
  ++counters_.messages;
  if (in.stamp_nanosec >= 1'000'000'000u || in.stamp_sec < 0) {
    ++counters_.dropped_bad_stamp;
    return;
  }
  if (in.gyro_cov0 == -1.0 || in.accel_cov0 == -1.0) {
    ++counters_.dropped_not_provided;
    return;
  }
  if (!in.gyro_radps.allFinite() || !in.accel_mps2.allFinite()) {
    ++counters_.dropped_nonfinite;
    return;
  }
  const std::string& want = params_.frame_id.empty() ? frame_id_ : params_.frame_id;
  if (!want.empty() && in.frame_id != want) {
    ++counters_.dropped_frame_mismatch;
    return;
  }
  if (frame_id_.empty()) frame_id_ = in.frame_id;

  const int64_t stamp_ns = RosTimeToNs(in.stamp_sec, in.stamp_nanosec);
  ImuOutput o;
  o.imu.stamp_ns = stamp_ns;
  o.imu.accel_mps2 = in.accel_mps2;
  o.imu.gyro_radps = in.gyro_radps;
  o.receive_stamp_ns = in.receive_ns;
  // The Imu topic's sensor_sample_time: the header stamp in µs, mod 2³² (the mapper's ticks).
  o.sample_time_ticks = static_cast<uint32_t>(static_cast<uint64_t>(stamp_ns / 1000));

  if (params_.stamp == Ros2ImuStamp::kHeader) {
    if (stamp_ns - in.receive_ns > static_cast<int64_t>(params_.max_future_s * 1e9)) {
      ++counters_.dropped_future;
      return;
    }
    Release(o, out);
    return;
  }

  const bool reset = clock_.Observe(o.sample_time_ticks, in.receive_ns);
  if (reset) {
    counters_.dropped_clock_reset += held_.size();
    held_.clear();
  }
  switch (clock_.state()) {
    case ClockState::kTracking:
      while (!held_.empty()) {
        Release(held_.front(), out);
        held_.pop_front();
      }
      Release(o, out);
      break;
    case ClockState::kStarting:
      held_.push_back(o);
      break;
    case ClockState::kRejected:
      counters_.dropped_rejected += held_.size() + 1;
      held_.clear();
      break;
  }
}

}  // namespace roamer::can
