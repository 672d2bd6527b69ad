#pragma once
// SensorClockMapper: maps a sensor's free-running sample-time counter (Xsens SampleTimeFine, u32
// ticks) to the host clock, online.
//
// Model. A sample taken at sensor time s (seconds since the counter's epoch) is received at host
// time r = a + b·s + d, with offset a, rate b = 1 + drift (crystal, tens of ppm) and a delay
// d = d_min + q, q ≥ 0 (bus queueing, driver and scheduling latency: one-sided, heavy-tailed).
// A least-squares line through (s, r) would be biased by the mean of q and pulled by its tail; the
// points with the smallest delay are the informative ones. So, as in Moon, Skelly & Towsley,
// "Estimation and removal of clock skew from network delay measurements" (INFOCOM 1999), we fit the
// line that lies under all points and minimises the sum of their distances to it. Its solution is
// the edge of the lower convex hull of the points that spans their mean s. To bound cost at 400 Hz
// we first min-filter the points into bins (bin_s) and keep a sliding window (window_s) of bin
// minima, so the estimate follows drift changes (temperature) and forgets start-up transients.
//
// The mapped stamp a + b·s − latency_s is the sample instant on the host clock up to the unknown
// constant d_min (latency_s lets the user remove a known transport latency). It moves smoothly:
// a new bin minimum tilts the line by a fraction of a microsecond at the current s.
//
// Resets. The u32 counter wraps (every 4.97 days at 10 kHz): the modular difference of consecutive
// ticks handles that without a reset. A sensor restart makes the ticks jump back (modular
// difference ≥ 2³¹), and a restart during a reception gap makes sensor and host elapsed times
// disagree by more than reset_threshold_s: both re-initialise the estimate (counted).
//
// Tick-unit check. The first check_samples increments must agree with the configuration: the
// median tick increment · tick_s must equal 1/output_rate (within period_tolerance), and so must
// the median host receive increment. Otherwise the configuration contradicts the data (wrong
// tick unit, wrong rate, or both); the state is kRejected with the reason, and the check repeats
// on the next increments so a corrected sensor recovers.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "roamer/core/status.h"

namespace roamer::can {

struct SensorClockParams {
  double window_s = 30.0;          ///< sliding window of the lower-envelope fit [s]
  double bin_s = 0.25;             ///< min-filter bin length [s]
  double max_drift_ppm = 500.0;    ///< fitted rate is clamped to 1 ± this [ppm]
  double reset_threshold_s = 0.5;  ///< |Δsensor − Δhost| above this re-initialises [s]
  int check_samples = 40;          ///< increments used by the tick-unit check
  double period_tolerance = 0.1;   ///< allowed relative period mismatch in the check [1]
  double latency_s = 0.0;          ///< known constant transport latency subtracted [s]

  Status Validate() const;
};

enum class ClockState : uint8_t {
  kStarting = 0,  ///< collecting increments for the tick-unit check
  kTracking = 1,  ///< check passed: Map() gives host stamps
  kRejected = 2,  ///< the configuration contradicts the data (see reason())
};
const char* ToString(ClockState s);

struct ClockCounters {
  uint64_t observations = 0;    ///< samples observed
  uint64_t resets = 0;          ///< re-initialisations (ticks went back or jumped vs host time)
  uint64_t repeated_ticks = 0;  ///< observations with the same tick as the previous (ignored)
  uint64_t check_failures = 0;  ///< tick-unit checks that failed
};

class SensorClockMapper {
 public:
  /// tick_s: sensor tick [s]; nominal_period_s: 1/output rate [s]. Params must be valid.
  SensorClockMapper(const SensorClockParams& p, double tick_s, double nominal_period_s);

  /// Observes one sample (its counter value and receive stamp). Returns true if this observation
  /// re-initialised the estimate (a sensor reset): earlier ticks no longer map.
  bool Observe(uint32_t ticks, int64_t receive_ns);

  /// Host stamp [ns] of a sample with counter value `ticks` of the current epoch (ticks within
  /// ±2³¹ of the last observed one). Meaningful once at least one observation was made.
  int64_t Map(uint32_t ticks) const;

  ClockState state() const { return state_; }
  /// Why the state is kRejected (empty otherwise).
  const std::string& reason() const { return reason_; }
  const ClockCounters& counters() const { return counters_; }
  /// Current rate estimate minus one [ppm] (sensor seconds → host seconds).
  double drift_ppm() const { return (beta_ - 1.0) * 1e6; }

 private:
  struct Point {
    double s;  // sensor time since epoch start [s]
    double r;  // receive time since epoch start [s]
  };
  void Reinitialise(uint32_t ticks, int64_t receive_ns);
  void AddPoint(const Point& p);
  void Fit();
  void RunCheck();

  SensorClockParams p_;
  double tick_s_;
  double nominal_period_s_;
  ClockState state_ = ClockState::kStarting;
  std::string reason_;
  ClockCounters counters_;

  bool initialised_ = false;
  uint32_t last_ticks_ = 0;
  int64_t last_unwrapped_ = 0;  // ticks since epoch start
  int64_t last_receive_ns_ = 0;
  int64_t epoch_receive_ns_ = 0;  // receive stamp of the epoch's first observation

  std::deque<std::pair<int64_t, Point>> bins_;  // (bin index, min-delay point), oldest first
  double alpha_ = 0.0;                          // r = alpha + beta·s  [s]
  double beta_ = 1.0;

  std::vector<int64_t> tick_increments_;
  std::vector<int64_t> host_increments_ns_;
};

}  // namespace roamer::can
