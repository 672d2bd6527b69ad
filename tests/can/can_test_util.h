#pragma once
// Helpers for the CAN tests: a synthetic Xsens stream.
#include <cstdint>
#include <vector>

#include "roamer/can/xsens.h"

namespace roamer::can::testing {

/// The sample of index k of a synthetic stream (distinct values per sample).
inline XsensSample MakeSample(uint32_t k, uint32_t ticks_per_sample = 25, uint32_t tick0 = 1000) {
  XsensSample s;
  s.sample_time_ticks = tick0 + k * ticks_per_sample;
  s.group_counter = static_cast<uint16_t>(k);
  s.status = 0x00000003;
  s.accel_mps2 = Vec3(0.01 * (k % 100), -0.02 * (k % 50), 9.81);
  s.gyro_radps = Vec3(0.001 * (k % 200), 0.0, -0.002 * (k % 100));
  return s;
}

/// Frames of one sample with receive stamps spaced 100 µs apart starting at t_ns.
inline std::vector<TimedFrame> Timed(const std::vector<CanFrame>& frames, int64_t t_ns) {
  std::vector<TimedFrame> out;
  for (const CanFrame& f : frames) {
    out.push_back(TimedFrame{t_ns, "can0", f});
    t_ns += 100'000;
  }
  return out;
}

}  // namespace roamer::can::testing
