#pragma once
// XsensImuPipeline: CAN frames in, host-stamped ImuSamples out. It chains XsensAssembler
// (frames → complete samples) and SensorClockMapper (SampleTime → host clock) and holds the
// samples of the start-up tick-unit check until the check passes, so none is lost or published
// with an unchecked stamp. The service only converts and publishes what comes out.
#include <cstdint>
#include <deque>
#include <vector>

#include "roamer/can/sensor_clock.h"
#include "roamer/can/xsens_assembler.h"
#include "roamer/core/measurements.h"
#include "roamer/core/vehicle.h"

namespace roamer::can {

/// One output sample with the sensor-side diagnostics the Imu topic carries.
struct ImuOutput {
  ImuSample imu;                   ///< stamp_ns mapped to the host clock; seq = GroupCounter
  uint32_t sample_time_ticks = 0;  ///< raw SampleTimeFine [ticks]
  int64_t receive_stamp_ns = 0;    ///< host receive time of the SampleTime frame [ns]
};

struct ImuPipelineCounters {
  uint64_t published = 0;            ///< samples output
  uint64_t dropped_rejected = 0;     ///< samples not output because the config contradicts data
  uint64_t dropped_clock_reset = 0;  ///< held start-up samples discarded by a clock reset
  uint64_t dropped_nonfinite = 0;    ///< samples with a non-finite value (cannot happen from int16)
  uint64_t dropped_out_of_order = 0;  ///< mapped stamp not after the previous output's
  uint64_t dropped_unchecked = 0;     ///< held samples when the stream ended before the check
  uint64_t flagged_clipped = 0;       ///< output with kImuStatusClip* set (by the sensor or by range)
};

class XsensImuPipeline {
 public:
  /// Both configs must be valid. `spec` gives the measurement range: a sample at or beyond it on
  /// an axis (or at an int16 limit of the CAN encoding) is output with that axis' clip bit set.
  XsensImuPipeline(const XsensCanConfig& can, const SensorClockParams& clock,
                   const ImuNoiseSpec& spec = ImuNoiseSpec{});

  /// Feeds one frame; appends the samples it releases (0, 1, or the held start-up samples).
  void Push(const TimedFrame& f, std::vector<ImuOutput>* out);
  /// End of stream: counts an open incomplete group and held samples as dropped.
  void Flush();

  const XsensCounters& assembler_counters() const { return assembler_.counters(); }
  const ClockCounters& clock_counters() const { return clock_.counters(); }
  const ImuPipelineCounters& counters() const { return counters_; }
  ClockState clock_state() const { return clock_.state(); }
  const std::string& clock_reason() const { return clock_.reason(); }
  double drift_ppm() const { return clock_.drift_ppm(); }

 private:
  void Release(const AssembledSample& a, std::vector<ImuOutput>* out);

  XsensCanConfig can_;
  ImuNoiseSpec spec_;
  XsensAssembler assembler_;
  SensorClockMapper clock_;
  ImuPipelineCounters counters_;
  std::deque<AssembledSample> held_;
  bool have_last_stamp_ = false;
  int64_t last_stamp_ns_ = 0;
};

}  // namespace roamer::can
