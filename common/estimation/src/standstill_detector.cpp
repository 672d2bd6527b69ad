#include "roamer/estimation/standstill_detector.h"

#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"

namespace roamer::estimation {

namespace {
// Keep a little more than the window so late queries (nodes inserted behind the newest sample)
// still find their data.
constexpr double kKeepExtraS = 2.0;
}  // namespace

void StandstillDetector::AddImu(const ImuSample& s) {
  if (!imu_.empty() && s.stamp_ns <= imu_.back().stamp_ns) return;
  imu_.push_back(s);
  const int64_t keep_ns = SecondsToNs(params_.window_s + kKeepExtraS);
  while (!imu_.empty() && s.stamp_ns - imu_.front().stamp_ns > keep_ns) imu_.pop_front();
}

void StandstillDetector::AddRadar(const RadarVelocityMeasurement& m) {
  if (!m.valid || !std::isfinite(m.radial_speed_mps)) return;
  // Radar may arrive out of order by a little; insert sorted.
  auto it = std::upper_bound(radar_.begin(), radar_.end(), m.stamp_ns,
                             [](int64_t t, const RadarVelocityMeasurement& r) { return t < r.stamp_ns; });
  radar_.insert(it, m);
  const int64_t keep_ns = SecondsToNs(params_.radar_window_s + kKeepExtraS);
  while (!radar_.empty() && radar_.back().stamp_ns - radar_.front().stamp_ns > keep_ns) {
    radar_.pop_front();
  }
}

bool StandstillDetector::IsStill(int64_t t_ns) const {
  if (!params_.enabled) return false;
  const int64_t t0 = t_ns - SecondsToNs(params_.window_s);
  Vec3 s1 = Vec3::Zero(), s2 = Vec3::Zero(), g1 = Vec3::Zero(), g2 = Vec3::Zero();
  int n = 0;
  int64_t first = 0, last = 0;
  for (const auto& s : imu_) {
    if (s.stamp_ns < t0 || s.stamp_ns > t_ns) continue;
    if (n == 0) first = s.stamp_ns;
    last = s.stamp_ns;
    s1 += s.accel_mps2;
    s2 += s.accel_mps2.cwiseAbs2();
    g1 += s.gyro_radps;
    g2 += s.gyro_radps.cwiseAbs2();
    ++n;
  }
  // The window must be (nearly) covered.
  if (n < 5 || NsToSeconds(last - first) < 0.8 * params_.window_s) return false;
  const Vec3 am = s1 / n, gm = g1 / n;
  const Vec3 astd = (s2 / n - am.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const Vec3 gstd = (g2 / n - gm.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  if (astd.maxCoeff() > params_.max_accel_std_mps2 || gstd.maxCoeff() > params_.max_gyro_std_radps) {
    return false;
  }
  if (!use_radar_) return true;
  const int64_t r0 = t_ns - SecondsToNs(params_.radar_window_s);
  int beams = 0;
  for (const auto& r : radar_) {
    if (r.stamp_ns < r0 || r.stamp_ns > t_ns) continue;
    if (std::abs(r.radial_speed_mps) > params_.max_radar_speed_mps) return false;
    ++beams;
  }
  return beams > 0;
}

}  // namespace roamer::estimation
