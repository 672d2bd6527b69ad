#include "roamer/can/xsens_imu_pipeline.h"

namespace roamer::can {

XsensImuPipeline::XsensImuPipeline(const XsensCanConfig& can, const SensorClockParams& clock)
    : assembler_(can), clock_(clock, can.sample_time_tick_s, 1.0 / can.output_rate_hz) {}

void XsensImuPipeline::Release(const AssembledSample& a, std::vector<ImuOutput>* out) {
  ImuOutput o;
  o.imu.stamp_ns = clock_.Map(a.sample.sample_time_ticks);
  o.imu.seq = a.sample.group_counter;
  o.imu.accel_mps2 = a.sample.accel_mps2;
  o.imu.gyro_radps = a.sample.gyro_radps;
  o.imu.status = a.sample.status;
  o.sample_time_ticks = a.sample.sample_time_ticks;
  o.receive_stamp_ns = a.receive_stamp_ns;
  if (!o.imu.accel_mps2.allFinite() || !o.imu.gyro_radps.allFinite()) {
    ++counters_.dropped_nonfinite;
    return;
  }
  // Consumers (preintegration) need strictly increasing stamps; the mapper is monotonic within
  // an epoch, so this only trips right after a reset onto an earlier host time.
  if (have_last_stamp_ && o.imu.stamp_ns <= last_stamp_ns_) {
    ++counters_.dropped_out_of_order;
    return;
  }
  have_last_stamp_ = true;
  last_stamp_ns_ = o.imu.stamp_ns;
  ++counters_.published;
  out->push_back(o);
}

void XsensImuPipeline::Push(const TimedFrame& f, std::vector<ImuOutput>* out) {
  const auto a = assembler_.Push(f);
  if (!a) return;
  const bool reset = clock_.Observe(a->sample.sample_time_ticks, a->receive_stamp_ns);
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
      Release(*a, out);
      break;
    case ClockState::kStarting:
      held_.push_back(*a);
      break;
    case ClockState::kRejected:
      counters_.dropped_rejected += held_.size() + 1;
      held_.clear();
      break;
  }
}

void XsensImuPipeline::Flush() {
  assembler_.Flush();
  if (!held_.empty()) {
    // Stream ended before the tick-unit check could run: these were never checked.
    counters_.dropped_unchecked += held_.size();
    held_.clear();
  }
}

}  // namespace roamer::can
