#include "roamer/supervision/lidar_consistency.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace roamer::supervision {

void LidarConsistency::AddLidarStep(int64_t t0, int64_t t1, double translation_m) {
  if (t1 <= t0 || !std::isfinite(translation_m)) return;
  lidar_.push_back({t1, translation_m / ((t1 - t0) * 1e-9)});
}
void LidarConsistency::AddRadarForwardSpeed(int64_t t, double v) {
  if (std::isfinite(v)) radar_.push_back({t, v});
}
void LidarConsistency::AddEstimatorForwardSpeed(int64_t t, double v) {
  if (std::isfinite(v)) est_.push_back({t, std::abs(v)});
}

void LidarConsistency::Trim(std::deque<Sample>* d, int64_t now_ns) const {
  const int64_t w = static_cast<int64_t>(p_.window_s * 1e9);
  while (!d->empty() && d->front().t < now_ns - w) d->pop_front();
}

std::optional<double> LidarConsistency::Median(const std::deque<Sample>& d, int min_samples) {
  if (static_cast<int>(d.size()) < min_samples) return std::nullopt;
  std::vector<double> v;
  v.reserve(d.size());
  for (const auto& s : d) v.push_back(s.v);
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

bool LidarConsistency::Evaluate(int64_t now_ns) {
  Trim(&lidar_, now_ns);
  Trim(&radar_, now_ns);
  Trim(&est_, now_ns);
  last_lidar_ = Median(lidar_, p_.min_samples);
  std::optional<double> ref = Median(radar_, p_.min_samples);
  const char* ref_name = "radar";
  if (!ref) {
    ref = Median(est_, p_.min_samples);
    ref_name = "estimator";
  }
  last_ref_ = ref;
  if (!last_lidar_ || !ref) return degraded_;  // not enough evidence: keep the verdict
  const double diff = std::abs(*last_lidar_ - *ref);
  const bool bad = diff > p_.abs_tol_mps + p_.rel_tol * std::abs(*ref);
  if (bad) {
    good_since_ = -1;
    if (bad_since_ < 0) bad_since_ = now_ns;
    if (!degraded_ && now_ns - bad_since_ >= static_cast<int64_t>(p_.hold_s * 1e9)) {
      degraded_ = true;
    }
    char buf[128];
    std::snprintf(buf, sizeof buf, "lidar implies %.2f m/s, %s %.2f m/s", *last_lidar_, ref_name, *ref);
    reason_ = buf;
  } else {
    bad_since_ = -1;
    if (good_since_ < 0) good_since_ = now_ns;
    if (degraded_ && now_ns - good_since_ >= static_cast<int64_t>(p_.clear_s * 1e9)) degraded_ = false;
  }
  return degraded_;
}

}  // namespace roamer::supervision
