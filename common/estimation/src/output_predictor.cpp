#include "roamer/estimation/output_predictor.h"

#include <algorithm>

#include "roamer/core/time.h"

namespace roamer::estimation {

OutputPredictor::OutputPredictor(const ImuNoiseSpec& imu, size_t max_samples)
    : max_samples_(std::max<size_t>(max_samples, 2)), propagator_(imu) {}

void OutputPredictor::SetBase(const EstimatorState& node) {
  std::lock_guard<std::mutex> l(base_mu_);
  base_ = node;
}

void OutputPredictor::SetStatus(OutputMode mode, uint32_t flags) {
  mode_.store(static_cast<uint8_t>(mode), std::memory_order_relaxed);
  flags_.store(flags & ~static_cast<uint32_t>(kFlagSmoothed), std::memory_order_relaxed);
}

std::optional<EstimatorState> OutputPredictor::Predict(const ImuSample& s) {
  std::lock_guard<std::mutex> l(mu_);
  if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) return std::nullopt;
  if (!samples_.empty() && s.stamp_ns <= samples_.back().stamp_ns) return std::nullopt;
  samples_.push_back(s);
  while (samples_.size() > max_samples_) samples_.pop_front();
  bool rebased = false;
  std::optional<EstimatorState> newer;
  {
    std::lock_guard<std::mutex> lb(base_mu_);
    newer.swap(base_);
  }
  if (newer) {
    const EstimatorState b = *newer;
    // A base older than the kept samples (or newer than s) cannot be caught up: ignored, and
    // this sample continues the previous base.
    if (b.stamp_ns >= samples_.front().stamp_ns && b.stamp_ns <= s.stamp_ns) {
      rebased = true;
      propagator_.Reset(b);
      last_stamp_ns_ = b.stamp_ns;
      // The sample in force at the node's time, then every later one up to s.
      size_t k = 0;
      while (k + 1 < samples_.size() && samples_[k + 1].stamp_ns <= b.stamp_ns) ++k;
      for (size_t j = k; j + 1 < samples_.size(); ++j) {
        const int64_t t0 = std::max(samples_[j].stamp_ns, last_stamp_ns_);
        const int64_t t1 = samples_[j + 1].stamp_ns;
        if (t1 > t0) propagator_.Integrate(samples_[j].accel_mps2, samples_[j].gyro_radps, NsToSeconds(t1 - t0));
        last_stamp_ns_ = t1;
      }
      propagator_.set_stamp(s.stamp_ns);
      ready_ = true;
    }
  }
  if (!rebased && ready_ && samples_.size() >= 2) {
    const ImuSample& prev = samples_[samples_.size() - 2];
    const int64_t t0 = std::max(prev.stamp_ns, last_stamp_ns_);
    if (s.stamp_ns > t0) propagator_.Integrate(prev.accel_mps2, prev.gyro_radps, NsToSeconds(s.stamp_ns - t0));
    last_stamp_ns_ = s.stamp_ns;
    propagator_.set_stamp(s.stamp_ns);
  }
  if (!ready_) return std::nullopt;
  EstimatorState out = propagator_.state();
  out.mode = static_cast<OutputMode>(mode_.load(std::memory_order_relaxed));
  out.flags = flags_.load(std::memory_order_relaxed);
  out.omega_imu_radps = s.gyro_radps - out.gyro_bias_radps;
  return out;
}

}  // namespace roamer::estimation
