#include "roamer/supervision/stamp_skew.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "roamer/core/time.h"

namespace roamer::supervision {

StampSkew::StampSkew(std::string sensor, const StampSkewParams& p) : sensor_(std::move(sensor)), p_(p) {}

void StampSkew::Add(int64_t stamp_ns, int64_t arrival_ns) {
  window_.push_back({arrival_ns, arrival_ns - stamp_ns});
  // Bounded without Evaluate calls too.
  const int64_t oldest = arrival_ns - SecondsToNs(p_.window_s);
  while (window_.front().arrival_ns < oldest) window_.pop_front();
}

std::optional<StampSkew::Verdict> StampSkew::Evaluate(int64_t now_ns) {
  const int64_t oldest = now_ns - SecondsToNs(p_.window_s);
  while (!window_.empty() && window_.front().arrival_ns < oldest) window_.pop_front();
  if (static_cast<int>(window_.size()) < p_.min_samples) return std::nullopt;
  std::vector<int64_t> lags;
  lags.reserve(window_.size());
  for (const auto& e : window_) lags.push_back(e.lag_ns);
  // Upper median: for an even count it is one of the samples, no averaging of two.
  std::nth_element(lags.begin(), lags.begin() + lags.size() / 2, lags.end());
  Verdict v;
  v.samples = static_cast<int>(lags.size());
  v.median_lag_s = NsToSeconds(lags[lags.size() / 2]);
  char buf[160];
  if (v.median_lag_s < -p_.max_ahead_s) {
    std::snprintf(buf, sizeof buf, "%s stamps %.0f ms ahead of the IMU clock (hosts' clocks not synchronised?)",
                  sensor_.c_str(), -v.median_lag_s * 1e3);
    v.skewed = true;
    v.reason = buf;
  } else if (v.median_lag_s > p_.max_lag_s) {
    std::snprintf(buf, sizeof buf, "%s stamps %.0f ms behind the IMU clock (clock behind, or latency > %.0f ms)",
                  sensor_.c_str(), v.median_lag_s * 1e3, p_.max_lag_s * 1e3);
    v.skewed = true;
    v.reason = buf;
  }
  return v;
}

}  // namespace roamer::supervision
