#pragma once
// The raw IMU samples of the smoother's window. Preintegration between two arbitrary times (node
// times need not be sample times) and the IMU-rate propagation both walk it with Segments():
// each interval between consecutive samples that overlaps [ta, tb] is clipped to it and integrated
// with the samples linearly interpolated at the clipped interval's midpoint (midpoint rule: second
// order in dt, and exact time-tying of nodes and measurements that fall between samples).
#include <deque>
#include <functional>

#include "roamer/core/measurements.h"

namespace roamer::estimation {

class SmootherImuBuffer {
 public:
  /// Appends a sample; returns false (and keeps nothing) unless it is strictly newer than the last.
  bool Add(const ImuSample& s);
  bool empty() const { return samples_.empty(); }
  size_t size() const { return samples_.size(); }
  int64_t front_ns() const { return samples_.front().stamp_ns; }
  int64_t back_ns() const { return samples_.back().stamp_ns; }
  const ImuSample& back() const { return samples_.back(); }
  /// Whether [ta, tb] lies inside the buffered time span.
  bool Covers(int64_t ta_ns, int64_t tb_ns) const;
  /// Linear interpolation of accel and gyro at t (clamped to the buffered span).
  void Interpolate(int64_t t_ns, Vec3* accel_mps2, Vec3* gyro_radps) const;
  /// Calls f(accel, gyro, dt_s) for each clipped interval of [ta, tb] in time order. Returns the
  /// integrated duration [s] (less than tb − ta only if the buffer does not cover the interval).
  double Segments(int64_t ta_ns, int64_t tb_ns,
                  const std::function<void(const Vec3&, const Vec3&, double)>& f) const;
  /// The stamp of the last sample at or before t; false if there is none.
  bool LastStampAtOrBefore(int64_t t_ns, int64_t* stamp_ns) const;
  /// Drops samples strictly older than the last sample at or before t (keeps one at/before t).
  void TrimBefore(int64_t t_ns);

 private:
  std::deque<ImuSample> samples_;
};

}  // namespace roamer::estimation
