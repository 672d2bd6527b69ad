#pragma once
// Clock check of one sensor stream against the IMU clock.
//
// Every State is stamped with the IMU's sample time, so the IMU host's clock is the estimator's
// clock; a radar or LiDAR sample stamped by another computer is fused at its stamp on that clock.
// If that computer's clock is off by δ, every such measurement is fused δ away from where it was
// taken (at 20 m/s, 10 ms is 0.2 m of LiDAR step in the wrong place).
//
// Observable without a common clock: the lag of a sample when it arrives,
//
//   lag = t_arrival (sample clock, i.e. the newest IMU stamp extrapolated) − stamp,
//
// is the sensor's true latency (sampling, processing, transport: >= 0) plus the stamp host's clock
// offset behind the IMU host's. A median lag below −max_ahead_s is a sample from the future: the
// sensor's clock is ahead, whatever its latency. A median lag above max_lag_s is a clock behind
// (or a latency the estimator's buffers were not sized for, which is as wrong for fusion). The
// median over a window ignores single late samples (a retransmission, a descheduled thread).
// The bounds cannot see an offset smaller than the sensor's latency variation: PTP/chrony keep
// hosts within well under a millisecond; this check catches hosts that are not synchronised.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "roamer/core/status.h"

namespace roamer::supervision {

struct StampSkewParams {
  double window_s = 2.0;      ///< median over the samples that arrived in this window [s]
  int min_samples = 10;       ///< fewer in the window: no verdict
  double max_ahead_s = 0.02;  ///< median lag below −max_ahead_s: stamp host's clock ahead [s]
  double max_lag_s = 0.5;     ///< median lag above this: clock behind, or far too late [s]
  Status Validate() const;
};

class StampSkew {
 public:
  StampSkew(std::string sensor, const StampSkewParams& p);

  /// A sample stamped `stamp_ns` arrived at `arrival_ns`, both on the sample (IMU) clock.
  void Add(int64_t stamp_ns, int64_t arrival_ns);

  struct Verdict {
    double median_lag_s = 0.0;  ///< median arrival − stamp over the window [s]
    int samples = 0;
    bool skewed = false;
    std::string reason;         ///< empty unless skewed
  };
  /// The window ending at `now_ns` (sample clock); nullopt below min_samples.
  std::optional<Verdict> Evaluate(int64_t now_ns);

  const std::string& sensor() const { return sensor_; }

 private:
  std::string sensor_;
  StampSkewParams p_;
  struct Entry {
    int64_t arrival_ns;
    int64_t lag_ns;
  };
  std::deque<Entry> window_;
};

}  // namespace roamer::supervision
