#include "roamer/can/xsens_imu_pipeline.h"

#include <algorithm>
#include <cmath>

namespace roamer::can {

namespace {

// Clip bits for one 3-axis value: an axis is clipped at or beyond the measurement range, or at
// an int16 limit of its CAN field (0x7FFF = +32767 LSB, 0x8000 = -32768 LSB; half an LSB of
// margin absorbs the decoder's rounding), whichever comes first.
uint32_t ClipBits(const Vec3& v, double range, double lsb, int first_bit) {
  const double limit = std::min(range, (32767.0 - 0.5) * lsb);
  uint32_t bits = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i]) >= limit) bits |= 1u << (first_bit + i);
  }
  return bits;
}

}  // namespace

XsensImuPipeline::XsensImuPipeline(const XsensCanConfig& can, const SensorClockParams& clock,
                                   const ImuNoiseSpec& spec)
    : can_(can), spec_(spec), assembler_(can), clock_(clock, can.sample_time_tick_s, 1.0 / can.output_rate_hz) {}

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
  // Published flagged, not dropped: the topic shows what the sensor sent, consumers skip it.
  o.imu.status |= ClipBits(o.imu.accel_mps2, spec_.accel_range_mps2, can_.accel_lsb_mps2, 8) |
                  ClipBits(o.imu.gyro_radps, spec_.gyro_range_radps, can_.gyro_lsb_radps, 11);
  // Consumers (preintegration) need strictly increasing stamps; the mapper is monotonic within
  // an epoch, so this only trips right after a reset onto an earlier host time.
  if (have_last_stamp_ && o.imu.stamp_ns <= last_stamp_ns_) {
    ++counters_.dropped_out_of_order;
    return;
  }
  have_last_stamp_ = true;
  last_stamp_ns_ = o.imu.stamp_ns;
  ++counters_.published;
  if (ImuSampleClipped(o.imu)) ++counters_.flagged_clipped;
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
