#include "roamer/estimation/smoother_status.h"

#include <ceres/cost_function.h>

#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"
#include "roamer/estimation/estimator_state.h"

namespace roamer::estimation {

namespace {
constexpr int64_t kWindowNs = 1'000'000'000;

double Median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double hi = v[mid];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + mid));
}
}  // namespace

void SmootherStatusTracker::SetClock(int64_t now_ns) {
  now_ns_ = std::max(now_ns_, now_ns);
  Trim();
}

void SmootherStatusTracker::Trim() {
  const int64_t from = now_ns_ - kWindowNs;
  for (auto& s : sensors_) {
    while (!s.events.empty() && s.events.front().t_ns < from) s.events.pop_front();
  }
  while (!solves_.empty() && solves_.front().t_ns < from) solves_.pop_front();
}

void SmootherStatusTracker::OnEvaluated(Sensor sensor, int64_t stamp_ns, double whitened_norm) {
  const double gate = sensor == kLidar ? kLidarGateSigma : kRadarGateSigma;
  PerSensor& s = sensors_[sensor];
  if (!(whitened_norm >= 0.0)) {  // not evaluable: neither fused nor rejected by the gate
    return;
  }
  const double ratio = whitened_norm / gate;
  const Outcome o = ratio <= 1.0 ? kFused : kRejected;
  s.events.push_back({now_ns_, o, ratio});
  if (o == kFused) s.last_fused_stamp_ns = std::max(s.last_fused_stamp_ns, stamp_ns);
}

void SmootherStatusTracker::OnImu(int64_t stamp_ns, bool accepted) {
  PerSensor& s = sensors_[kImu];
  s.events.push_back({now_ns_, accepted ? kFused : kRejected, -1.0});
  if (accepted) s.last_fused_stamp_ns = std::max(s.last_fused_stamp_ns, stamp_ns);
}

void SmootherStatusTracker::On(Sensor sensor, Outcome outcome) {
  sensors_[sensor].events.push_back({now_ns_, outcome, -1.0});
}

void SmootherStatusTracker::OnSolve(double solve_s, int iterations) {
  solves_.push_back({now_ns_, solve_s, iterations});
}

void SmootherStatusTracker::OnSkippedSolve() { solves_.push_back({now_ns_, 0.0, -1}); }

uint32_t SmootherStatusTracker::FusedFlags(bool uses_lidar, bool uses_radar) const {
  const int64_t recent = SecondsToNs(kFusedRecentS);
  auto fused = [&](const PerSensor& s) {
    return s.last_fused_stamp_ns >= 0 && now_ns_ - s.last_fused_stamp_ns <= recent;
  };
  uint32_t f = 0;
  if (uses_lidar && fused(sensors_[kLidar])) f |= kFlagLidarFused;
  if (uses_radar && fused(sensors_[kRadar])) f |= kFlagRadarFused;
  return f;
}

void SmootherStatusTracker::FillSensor(const PerSensor& s, int64_t now_ns, SensorFusionStatus* out) {
  *out = SensorFusionStatus{};
  std::vector<double> ratios;
  for (const Event& e : s.events) {
    switch (e.outcome) {
      case kFused: ++out->fused; break;
      case kRejected: ++out->rejected; break;
      case kTooLate: ++out->too_late; break;
      case kDecimated: ++out->decimated; break;
    }
    if (e.ratio >= 0.0) ratios.push_back(e.ratio);
  }
  if (!ratios.empty()) {
    out->test_ratio_max = *std::max_element(ratios.begin(), ratios.end());
    out->test_ratio = Median(std::move(ratios));
  }
  if (s.last_fused_stamp_ns >= 0) out->since_fused_s = std::max(0.0, NsToSeconds(now_ns - s.last_fused_stamp_ns));
}

void SmootherStatusTracker::Fill(SmootherStatus* out) const {
  out->stamp_ns = now_ns_;
  FillSensor(sensors_[kImu], now_ns_, &out->imu);
  FillSensor(sensors_[kLidar], now_ns_, &out->lidar);
  FillSensor(sensors_[kRadar], now_ns_, &out->radar);
  std::vector<double> times;
  double iterations = 0.0;
  out->solves = out->skipped_solves = out->iterations_max = 0;
  for (const SolveEvent& e : solves_) {
    if (e.iterations < 0) {
      ++out->skipped_solves;
      continue;
    }
    ++out->solves;
    times.push_back(e.solve_s);
    iterations += e.iterations;
    out->iterations_max = std::max<uint32_t>(out->iterations_max, static_cast<uint32_t>(e.iterations));
  }
  out->solve_time_max_s = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
  out->solve_time_p50_s = times.empty() ? 0.0 : Median(times);
  out->iterations_mean = out->solves ? iterations / out->solves : 0.0;
}

double WhitenedResidualNorm(const ceres::CostFunction& cost, const std::vector<double*>& blocks) {
  const int m = cost.num_residuals();
  if (m <= 0 || blocks.size() != cost.parameter_block_sizes().size()) return -1.0;
  std::vector<double> r(static_cast<size_t>(m));
  std::vector<const double*> x(blocks.begin(), blocks.end());
  if (!cost.Evaluate(x.data(), r.data(), nullptr)) return -1.0;
  double sq = 0.0;
  for (double v : r) sq += v * v;
  return std::isfinite(sq) ? std::sqrt(sq) : -1.0;
}

}  // namespace roamer::estimation
