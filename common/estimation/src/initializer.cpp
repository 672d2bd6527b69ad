#include "roamer/estimation/initializer.h"

#include <cmath>

#include "roamer/core/time.h"

namespace roamer::estimation {

InitialEstimate StaticInitializer::Estimate(const std::deque<ImuSample>& samples) {
  InitialEstimate e;
  e.samples = static_cast<int>(samples.size());
  if (samples.empty()) return e;
  Vec3 fa = Vec3::Zero(), wa = Vec3::Zero(), fa2 = Vec3::Zero(), wa2 = Vec3::Zero();
  for (const auto& s : samples) {
    fa += s.accel_mps2;
    wa += s.gyro_radps;
    fa2 += s.accel_mps2.cwiseAbs2();
    wa2 += s.gyro_radps.cwiseAbs2();
  }
  const double n = static_cast<double>(samples.size());
  const Vec3 f = fa / n;
  const Vec3 w = wa / n;
  e.accel_std_mps2 = (fa2 / n - f.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  e.gyro_std_radps = (wa2 / n - w.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  e.stamp_ns = samples.back().stamp_ns;
  e.gravity_mps2 = f.norm();
  e.gyro_bias_radps = w;
  // At rest f_I = R_worldimuᵀ (0, 0, g): with R = Rz(yaw) Ry(pitch) Rx(roll) this gives
  // roll = atan2(f_y, f_z), pitch = atan2(−f_x, √(f_y² + f_z²)).
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
  e.R_world_imu = FromRollPitchYaw(roll, pitch, 0.0);
  return e;
}

std::optional<InitialEstimate> StaticInitializer::AddImu(const ImuSample& s) {
  if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite() ||
      (!samples_.empty() && s.stamp_ns <= samples_.back().stamp_ns)) {
    ++ignored_;
    return std::nullopt;
  }
  samples_.push_back(s);
  const int64_t span_ns = SecondsToNs(params_.duration_s);
  while (samples_.size() > 1 && s.stamp_ns - samples_.front().stamp_ns > span_ns) {
    samples_.pop_front();
  }
  // Require (nearly) the full duration: the front sample is at most one period inside.
  if (s.stamp_ns - samples_.front().stamp_ns < span_ns - SecondsToNs(0.01) || samples_.size() < 10) {
    reason_ = "collecting";
    return std::nullopt;
  }
  InitialEstimate e = Estimate(samples_);
  if (e.accel_std_mps2.maxCoeff() > params_.max_accel_std_mps2) {
    reason_ = "moving: accel std above threshold";
    return std::nullopt;
  }
  if (e.gyro_std_radps.maxCoeff() > params_.max_gyro_std_radps ||
      e.gyro_bias_radps.norm() > params_.max_gyro_mean_radps) {
    reason_ = "moving: gyro std or mean above threshold";
    return std::nullopt;
  }
  if (e.gravity_mps2 < params_.min_gravity_mps2 || e.gravity_mps2 > params_.max_gravity_mps2) {
    reason_ = "implausible gravity magnitude";
    return std::nullopt;
  }
  reason_ = "initialised";
  return e;
}

}  // namespace roamer::estimation
