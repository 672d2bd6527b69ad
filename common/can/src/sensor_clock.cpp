#include "roamer/can/sensor_clock.h"

#include "roamer/can/param_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace roamer::can {
namespace {

template <typename T>
T Median(std::vector<T> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

Status SensorClockParams::Validate() const {
  if (Status s = CheckRanges(SensorClockParamTable(), *this); !s) return s;
  if (bin_s * 2.0 > window_s) return Status::Error("bin_s: must be at most half of window_s");
  return Status::Ok();
}

const char* ToString(ClockState s) {
  switch (s) {
    case ClockState::kStarting:
      return "starting";
    case ClockState::kTracking:
      return "tracking";
    case ClockState::kRejected:
      return "rejected";
  }
  return "?";
}

SensorClockMapper::SensorClockMapper(const SensorClockParams& p, double tick_s,
                                     double nominal_period_s)
    : p_(p), tick_s_(tick_s), nominal_period_s_(nominal_period_s) {}

void SensorClockMapper::Reinitialise(uint32_t ticks, int64_t receive_ns) {
  initialised_ = true;
  last_ticks_ = ticks;
  last_unwrapped_ = 0;
  last_receive_ns_ = receive_ns;
  epoch_receive_ns_ = receive_ns;
  bins_.clear();
  // Keep beta_: the crystal's drift survives a sensor restart and seeds the new epoch.
  alpha_ = 0.0;
  tick_increments_.clear();
  host_increments_ns_.clear();
  if (state_ == ClockState::kTracking) state_ = ClockState::kStarting;
  AddPoint({0.0, 0.0});
  Fit();
}

bool SensorClockMapper::Observe(uint32_t ticks, int64_t receive_ns) {
  ++counters_.observations;
  if (!initialised_) {
    Reinitialise(ticks, receive_ns);
    return false;
  }
  const uint32_t d = ticks - last_ticks_;  // modular: a u32 wrap is a small forward step
  if (d == 0) {
    ++counters_.repeated_ticks;
    return false;
  }
  const double d_sensor_s = static_cast<double>(d) * tick_s_;
  const double d_host_s = static_cast<double>(receive_ns - last_receive_ns_) * 1e-9;
  if (d >= 0x80000000u || std::abs(d_sensor_s - d_host_s) > p_.reset_threshold_s) {
    ++counters_.resets;
    Reinitialise(ticks, receive_ns);
    return true;
  }
  if (static_cast<int>(tick_increments_.size()) < p_.check_samples) {
    tick_increments_.push_back(d);
    host_increments_ns_.push_back(receive_ns - last_receive_ns_);
    if (static_cast<int>(tick_increments_.size()) == p_.check_samples) RunCheck();
  }
  last_unwrapped_ += d;
  last_ticks_ = ticks;
  last_receive_ns_ = receive_ns;
  AddPoint({static_cast<double>(last_unwrapped_) * tick_s_,
            static_cast<double>(receive_ns - epoch_receive_ns_) * 1e-9});
  Fit();
  return false;
}

void SensorClockMapper::RunCheck() {
  const double sensor_period_s = static_cast<double>(Median(tick_increments_)) * tick_s_;
  const double host_period_s = static_cast<double>(Median(host_increments_ns_)) * 1e-9;
  char why[320];
  why[0] = '\0';
  if (std::abs(sensor_period_s / nominal_period_s_ - 1.0) > p_.period_tolerance) {
    std::snprintf(why, sizeof(why),
                  "SampleTime advances %lld ticks per sample = %.4f ms at sample_time_tick_s "
                  "%.3g, but output_rate_hz %.6g means %.4f ms: the tick unit or the output rate "
                  "is configured wrong",
                  static_cast<long long>(Median(tick_increments_)), sensor_period_s * 1e3, tick_s_,
                  1.0 / nominal_period_s_, nominal_period_s_ * 1e3);
  } else if (std::abs(host_period_s / nominal_period_s_ - 1.0) > p_.period_tolerance) {
    std::snprintf(why, sizeof(why),
                  "samples arrive every %.4f ms (median) but output_rate_hz %.6g and the "
                  "SampleTime ticks both mean %.4f ms: the tick unit and the output rate are both "
                  "configured wrong",
                  host_period_s * 1e3, 1.0 / nominal_period_s_, nominal_period_s_ * 1e3);
  }
  if (why[0] != '\0') {
    ++counters_.check_failures;
    state_ = ClockState::kRejected;
    reason_ = why;
  } else {
    state_ = ClockState::kTracking;
    reason_.clear();
  }
  // A rejected config is re-checked on the next increments (the sensor may be reconfigured).
  if (state_ == ClockState::kRejected) {
    tick_increments_.clear();
    host_increments_ns_.clear();
  }
}

void SensorClockMapper::AddPoint(const Point& pt) {
  const int64_t bin = static_cast<int64_t>(std::floor(pt.s / p_.bin_s));
  // Min-filter: within a bin keep the point with the smallest delay r − β·s (β: current rate).
  if (!bins_.empty() && bins_.back().first == bin) {
    Point& held = bins_.back().second;
    if (pt.r - beta_ * pt.s < held.r - beta_ * held.s) held = pt;
  } else {
    bins_.emplace_back(bin, pt);
  }
  const int64_t keep = static_cast<int64_t>(std::ceil(p_.window_s / p_.bin_s));
  while (!bins_.empty() && bins_.front().first <= bin - keep) bins_.pop_front();
}

void SensorClockMapper::Fit() {
  const double max_drift = p_.max_drift_ppm * 1e-6;
  if (bins_.size() < 2) {
    const Point& q = bins_.back().second;
    alpha_ = q.r - beta_ * q.s;
    return;
  }
  // Lower convex hull (Andrew's monotone chain; bins are in increasing s).
  std::vector<Point> hull;
  hull.reserve(bins_.size());
  double mean_s = 0.0;
  for (const auto& [bin, q] : bins_) {
    mean_s += q.s;
    while (hull.size() >= 2) {
      const Point& a = hull[hull.size() - 2];
      const Point& b = hull.back();
      // Remove b if it lies on or above the segment a→q.
      if ((b.s - a.s) * (q.r - a.r) - (b.r - a.r) * (q.s - a.s) <= 0.0) {
        hull.pop_back();
      } else {
        break;
      }
    }
    hull.push_back(q);
  }
  mean_s /= static_cast<double>(bins_.size());
  size_t i = 0;
  while (i + 2 < hull.size() && hull[i + 1].s < mean_s) ++i;
  const Point& a = hull[i];
  const Point& b = hull[i + 1];
  double beta = (b.r - a.r) / (b.s - a.s);
  if (std::abs(beta - 1.0) <= max_drift) {
    beta_ = beta;
    alpha_ = a.r - beta * a.s;
    return;
  }
  // Slope outside the physical range (too few or too noisy bins): clamp it and put the line
  // under every point with that slope.
  beta_ = std::clamp(beta, 1.0 - max_drift, 1.0 + max_drift);
  alpha_ = hull.front().r - beta_ * hull.front().s;
  for (const Point& q : hull) alpha_ = std::min(alpha_, q.r - beta_ * q.s);
}

int64_t SensorClockMapper::Map(uint32_t ticks) const {
  const int32_t d = static_cast<int32_t>(ticks - last_ticks_);
  const double s = static_cast<double>(last_unwrapped_ + d) * tick_s_;
  const double r = alpha_ + beta_ * s - p_.latency_s;
  return epoch_receive_ns_ + static_cast<int64_t>(std::llround(r * 1e9));
}

}  // namespace roamer::can
