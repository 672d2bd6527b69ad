#include "roamer/estimation/initializer.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "roamer/core/radar_geometry.h"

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

// ------------------------------------------------------------------------- in motion

void InMotionInitializer::AddImu(const ImuSample& s) {
  if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) return;
  if (!imu_.empty() && s.stamp_ns <= imu_.back().stamp_ns) return;
  imu_.push_back(s);
  const int64_t keep_ns = SecondsToNs(params_.in_motion.window_s + 0.2);
  while (!imu_.empty() && s.stamp_ns - imu_.front().stamp_ns > keep_ns) imu_.pop_front();
  while (!radar_.empty() && s.stamp_ns - radar_.front().stamp_ns > keep_ns) radar_.pop_front();
}

void InMotionInitializer::AddRadar(const RadarVelocityMeasurement& m) {
  if (!m.valid || !std::isfinite(m.radial_speed_mps) || !std::isfinite(m.azimuth_rad) ||
      !std::isfinite(m.elevation_rad))
    return;
  if (!radar_.empty() && m.stamp_ns < radar_.back().stamp_ns) return;  // time order only
  radar_.push_back(m);
  const int64_t keep_ns = SecondsToNs(params_.in_motion.window_s + 0.2);
  while (radar_.size() > 1 && m.stamp_ns - radar_.front().stamp_ns > keep_ns) radar_.pop_front();
}

std::optional<InMotionEstimate> InMotionInitializer::TryEstimate() {
  const InMotionInitParams& P = params_.in_motion;
  if (imu_.size() < 10) {
    reason_ = "collecting IMU";
    return std::nullopt;
  }
  const int64_t t_e = imu_.back().stamp_ns;
  const int64_t t_s = t_e - SecondsToNs(P.window_s);
  if (imu_.front().stamp_ns > t_s) {
    reason_ = "collecting IMU";
    return std::nullopt;
  }
  // Attitude relative to the window start by gyro integration (zero-order hold), then re-based on
  // the newest sample: ΔR_t = R_eᵀ R_t.
  std::vector<int64_t> ts;
  std::vector<Mat3> R;  // R_{start, t}
  Mat3 Rc = Mat3::Identity();
  Vec3 f_sum = Vec3::Zero();
  std::vector<Vec3> f_start;  // specific force rotated into the start frame
  for (size_t k = 0; k < imu_.size(); ++k) {
    if (imu_[k].stamp_ns < t_s) continue;
    if (!ts.empty()) {
      const ImuSample& prev = imu_[k - 1];
      Rc = Rc * ExpSO3(prev.gyro_radps * NsToSeconds(imu_[k].stamp_ns - prev.stamp_ns));
    }
    ts.push_back(imu_[k].stamp_ns);
    R.push_back(Rc);
    f_start.push_back(Rc * imu_[k].accel_mps2);
  }
  const Mat3 Re_T = R.back().transpose();
  for (const Vec3& f : f_start) f_sum += Re_T * f;
  const Vec3 f_mean_e = f_sum / static_cast<double>(f_start.size());
  auto attitude_at = [&](int64_t t, Vec3* gyro) {
    size_t k = static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
    k = k == 0 ? 0 : k - 1;
    const size_t imu_k = imu_.size() - ts.size() + k;
    *gyro = imu_[imu_k].gyro_radps;
    const double dt = NsToSeconds(t - ts[k]);
    return Mat3(Re_T * R[k] * ExpSO3(*gyro * dt));  // ΔR_t = R_eᵀ R_t
  };

  // Beams in the window.
  std::vector<const RadarVelocityMeasurement*> beams;
  double az_min = 1e9, az_max = -1e9;
  for (const auto& m : radar_) {
    if (m.stamp_ns < t_s || m.stamp_ns > t_e) continue;
    beams.push_back(&m);
    az_min = std::min(az_min, m.azimuth_rad);
    az_max = std::max(az_max, m.azimuth_rad);
  }
  if (static_cast<int>(beams.size()) < P.min_beams) {
    reason_ = "in motion: " + std::to_string(beams.size()) + " valid radar beams in the window (need " +
              std::to_string(P.min_beams) + ")";
    return std::nullopt;
  }
  if (az_max - az_min < P.min_azimuth_span_rad) {
    reason_ = "in motion: radar beams span too little azimuth";
    return std::nullopt;
  }
  const Mat3 R_ri = T_imu_radar_.R.transpose();
  const Vec3 p_ir = T_imu_radar_.p;
  const int n = static_cast<int>(beams.size());
  Eigen::MatrixXd A(n, 6);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const RadarVelocityMeasurement& m = *beams[i];
    Vec3 w;
    const Mat3 dR = attitude_at(m.stamp_ns, &w);
    const double tau = NsToSeconds(m.stamp_ns - t_e);
    const Eigen::Matrix<double, 1, 3> c = -RadarBearing(m.azimuth_rad, m.elevation_rad).transpose() * R_ri;
    A.block<1, 3>(i, 0) = c * dR.transpose();
    A.block<1, 3>(i, 3) = tau * c * dR.transpose();
    b[i] = m.radial_speed_mps - c * w.cross(p_ir);
  }
  std::vector<bool> use(n, true);
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> N;
  double rms = 0.0;
  int used = 0;
  for (int pass = 0; pass < 2; ++pass) {
    N.setZero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    used = 0;
    for (int i = 0; i < n; ++i) {
      if (!use[i]) continue;
      N += A.row(i).transpose() * A.row(i);
      rhs += A.row(i).transpose() * b[i];
      ++used;
    }
    // Weak vertical rows (the beams hardly constrain it): v₀_z ~ 0 ± 1 m/s, a₀_z ~ 0 ± 2 m/s²,
    // in the units of the (unweighted) beam rows, whose σ is taken as kBeamSigma.
    constexpr double kBeamSigma = 0.1;
    N(2, 2) += std::pow(kBeamSigma / 1.0, 2);
    N(5, 5) += std::pow(kBeamSigma / 2.0, 2);
    x = N.ldlt().solve(rhs);
    double se = 0.0;
    for (int i = 0; i < n; ++i) {
      if (use[i]) se += std::pow(A.row(i).dot(x) - b[i], 2);
    }
    rms = std::sqrt(se / std::max(1, used));
    if (pass == 0) {
      const double gate = 3.0 * std::max(rms, 0.1);
      for (int i = 0; i < n; ++i) use[i] = std::abs(A.row(i).dot(x) - b[i]) <= gate;
    }
  }
  if (!x.allFinite() || used < P.min_beams) {
    reason_ = "in motion: radar speed fit failed";
    return std::nullopt;
  }
  if (rms > P.max_residual_rms_mps) {
    reason_ = "in motion: radar speed fit residual " + std::to_string(rms) + " m/s too large";
    return std::nullopt;
  }
  const Vec3 v0 = x.head<3>();
  const Vec3 a0 = x.tail<3>();
  if (v0.norm() < P.min_speed_mps) {
    reason_ = "in motion: too slow for radar initialisation (waiting for a standstill)";
    return std::nullopt;
  }
  const Vec3 g_e = a0 - f_mean_e;  // gravity in the I_e frame
  const double g = g_e.norm();
  if (g < params_.min_gravity_mps2 || g > params_.max_gravity_mps2) {
    reason_ = "in motion: implausible gravity from the fit (" + std::to_string(g) + " m/s^2)";
    return std::nullopt;
  }
  const Vec3 up = -g_e / g;  // f at rest: R_wiᵀ (0, 0, g)
  const double roll = std::atan2(up.y(), up.z());
  const double pitch = std::atan2(-up.x(), std::sqrt(up.y() * up.y() + up.z() * up.z()));
  InMotionEstimate e;
  e.stamp_ns = t_e;
  e.R_world_imu = FromRollPitchYaw(roll, pitch, 0.0);
  e.v_imu_mps = v0;
  const Eigen::Matrix<double, 6, 6> cov = N.inverse() * std::max(rms * rms, 0.05 * 0.05);
  e.v_cov_imu = cov.topLeftCorner<3, 3>();
  e.accel_imu_mps2 = a0;
  e.gravity_fit_mps2 = g;
  e.residual_rms_mps = rms;
  e.beams = used;
  reason_ = "initialised in motion";
  return e;
}

}  // namespace roamer::estimation
