#include "roamer/estimation/smoother_imu_buffer.h"

#include <algorithm>
#include <iterator>

#include "roamer/core/time.h"

namespace roamer::estimation {

namespace {
bool StampLess(const ImuSample& s, int64_t t) { return s.stamp_ns < t; }
}  // namespace

bool SmootherImuBuffer::Add(const ImuSample& s) {
  if (!samples_.empty() && s.stamp_ns <= samples_.back().stamp_ns) return false;
  samples_.push_back(s);
  return true;
}

bool SmootherImuBuffer::Covers(int64_t ta_ns, int64_t tb_ns) const {
  return !samples_.empty() && ta_ns >= samples_.front().stamp_ns &&
         tb_ns <= samples_.back().stamp_ns && ta_ns <= tb_ns;
}

void SmootherImuBuffer::Interpolate(int64_t t_ns, Vec3* accel_mps2, Vec3* gyro_radps) const {
  if (samples_.empty()) {
    accel_mps2->setZero();
    gyro_radps->setZero();
    return;
  }
  if (t_ns <= samples_.front().stamp_ns) {
    *accel_mps2 = samples_.front().accel_mps2;
    *gyro_radps = samples_.front().gyro_radps;
    return;
  }
  if (t_ns >= samples_.back().stamp_ns) {
    *accel_mps2 = samples_.back().accel_mps2;
    *gyro_radps = samples_.back().gyro_radps;
    return;
  }
  auto hi = std::lower_bound(samples_.begin(), samples_.end(), t_ns, StampLess);
  auto lo = hi - 1;
  const double a = static_cast<double>(t_ns - lo->stamp_ns) /
                   static_cast<double>(hi->stamp_ns - lo->stamp_ns);
  *accel_mps2 = (1.0 - a) * lo->accel_mps2 + a * hi->accel_mps2;
  *gyro_radps = (1.0 - a) * lo->gyro_radps + a * hi->gyro_radps;
}

double SmootherImuBuffer::Segments(
    int64_t ta_ns, int64_t tb_ns,
    const std::function<void(const Vec3&, const Vec3&, double)>& f) const {
  if (samples_.size() < 2 || tb_ns <= ta_ns) return 0.0;
  // First sample interval that ends after ta.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), ta_ns,
                             [](int64_t t, const ImuSample& s) { return t < s.stamp_ns; });
  if (it == samples_.begin()) it = samples_.begin() + 1;
  double total_s = 0.0;
  for (; it != samples_.end(); ++it) {
    const ImuSample& s0 = *(it - 1);
    const ImuSample& s1 = *it;
    const int64_t a = std::max(ta_ns, s0.stamp_ns);
    const int64_t b = std::min(tb_ns, s1.stamp_ns);
    if (b > a) {
      const double span = static_cast<double>(s1.stamp_ns - s0.stamp_ns);
      const double w = (0.5 * static_cast<double>(a + b) - static_cast<double>(s0.stamp_ns)) / span;
      const Vec3 acc = (1.0 - w) * s0.accel_mps2 + w * s1.accel_mps2;
      const Vec3 gyr = (1.0 - w) * s0.gyro_radps + w * s1.gyro_radps;
      const double dt = NsToSeconds(b - a);
      f(acc, gyr, dt);
      total_s += dt;
    }
    if (s1.stamp_ns >= tb_ns) break;
  }
  return total_s;
}

bool SmootherImuBuffer::LastStampAtOrBefore(int64_t t_ns, int64_t* stamp_ns) const {
  auto hi = std::upper_bound(samples_.begin(), samples_.end(), t_ns,
                             [](int64_t t, const ImuSample& s) { return t < s.stamp_ns; });
  if (hi == samples_.begin()) return false;
  *stamp_ns = std::prev(hi)->stamp_ns;
  return true;
}

void SmootherImuBuffer::TrimBefore(int64_t t_ns) {
  while (samples_.size() > 2 && samples_[1].stamp_ns <= t_ns) samples_.pop_front();
}

}  // namespace roamer::estimation
