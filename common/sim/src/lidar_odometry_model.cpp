#include "roamer/sim/lidar_odometry_model.h"

#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"
#include "roamer/sim/random.h"

namespace roamer::sim {
namespace {

Mat3 Rz(double a) {
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

}  // namespace

LidarOdometryModel::LidarOdometryModel(const Drive& drive, const Pose3& T_imu_lidar, double rate_hz,
                                       const LidarOdometryParams& params, uint64_t seed, bool noise)
    : drive_(drive), T_imu_lidar_(T_imu_lidar), rate_hz_(rate_hz), params_(params), seed_(seed), noise_(noise) {}

Pose3 LidarOdometryModel::T_world_odom() const {
  return drive_.truth().At(params_.first_sample_s).T_world_imu * T_imu_lidar_;
}

std::vector<LidarOdometrySample> LidarOdometryModel::Generate() const {
  RandomStream drift(seed_, "lidar.drift");
  RandomStream jitter(seed_, "lidar.jitter");
  RandomStream outl(seed_, "lidar.outliers");
  RandomStream lat(seed_, "lidar.latency");
  const LidarOdometryParams& p = params_;
  const double period = 1.0 / rate_hz_;
  const Pose3 T_odom_world = T_world_odom().Inverse();

  double scale_err = noise_ ? drift.Normal(p.scale_error_sigma) : 0.0;
  double yaw_rate = noise_ ? drift.Normal(p.yaw_drift_sigma_rad_per_m) : 0.0;
  const double z_rate = noise_ ? drift.Normal(p.z_drift_sigma) : 0.0;
  Vec3 tilt = Vec3::Zero();  // roll/pitch output error, odometry frame
  double z_err = 0.0;

  std::vector<LidarOdometrySample> out;
  Pose3 chain;  // reported pose before the output-only errors
  Pose3 prev_true;
  for (int64_t j = 0;; ++j) {
    const double t = p.first_sample_s + j * period;
    if (t > drive_.duration_s()) break;
    // The pose stamped t was registered at t − δt_lidar (calibration_error; zero by default).
    const double t_taken = drive_.scenario().calibration_error.LidarTakenAt(t, drive_.duration_s());
    const Pose3 T_true = T_odom_world * drive_.truth().At(t_taken).T_world_imu * T_imu_lidar_;
    LidarOdometrySample s;
    s.t_s = t;
    s.stamp_ns = drive_.t0_ns() + SecondsToNs(t);
    s.T_odom_lidar_true = T_true;
    const LidarDegradation* deg = nullptr;
    for (const LidarDegradation& d : p.degradations)
      if (t >= d.t_start_s && t < d.t_end_s) deg = &d;
    if (j > 0) {
      const Pose3 delta = prev_true.Inverse() * T_true;
      const double dist = delta.p.norm();
      Pose3 step = delta;
      if (noise_) {
        step.p = (1.0 + scale_err) * delta.p + NormalVec(&drift, p.step_trans_noise_frac * dist);
        // Yaw drift about the odometry vertical: Rz(δψ)·R_chain = R_chain·(R_chainᵀ Rz(δψ) R_chain).
        // R_chain is re-orthonormalised every step (the conjugation would amplify rounding).
        chain.R = NormalizeRotation(chain.R);
        const Mat3 yaw_err = chain.R.transpose() * Rz(yaw_rate * dist) * chain.R;
        step.R = NormalizeRotation(yaw_err * delta.R *
                                   ExpSO3(NormalVec(&drift, p.rot_walk_rad_per_sqrt_m * std::sqrt(dist))));
        scale_err += drift.Normal(p.scale_walk_per_sqrt_m * std::sqrt(dist));
        yaw_rate += drift.Normal(p.yaw_drift_walk_rad_per_m_sqrt_m * std::sqrt(dist));
        z_err += z_rate * dist;
        tilt.x() = std::clamp(tilt.x() + drift.Normal(p.tilt_walk_rad_per_sqrt_s * std::sqrt(period)),
                              -p.tilt_bound_rad, p.tilt_bound_rad);
        tilt.y() = std::clamp(tilt.y() + drift.Normal(p.tilt_walk_rad_per_sqrt_s * std::sqrt(period)),
                              -p.tilt_bound_rad, p.tilt_bound_rad);
      }
      if (deg) {
        switch (deg->kind) {
          case LidarDegradation::Kind::kUnderReport:
            step.p *= deg->scale;
            break;
          case LidarDegradation::Kind::kFreeze:
            step = Pose3::Identity();
            break;
          case LidarDegradation::Kind::kSlide:
            step.p += chain.R.transpose() * deg->slide_velocity_mps * period;
            break;
          case LidarDegradation::Kind::kDropout:
            break;  // the odometry keeps tracking internally; nothing is published
        }
      }
      chain = chain * step;
      // Outliers are drawn whatever the switches so that the noise-free chain equals the truth.
      const bool jump = outl.Uniform() < p.outlier_rate_per_s * period;
      if (noise_ && jump) {
        Vec6 xi;
        xi << NormalVec(&outl, p.outlier_rot_rad), NormalVec(&outl, p.outlier_trans_m);
        chain = chain * ExpSE3(xi);
        s.outlier = true;
      }
    }
    prev_true = T_true;
    Pose3 reported = chain;
    if (noise_) {
      reported.R = ExpSO3(Vec3(tilt.x(), tilt.y(), 0.0)) * reported.R;
      reported.p.z() += z_err;
      Vec6 xi;
      xi << NormalVec(&jitter, p.jitter_rot_rad), NormalVec(&jitter, p.jitter_trans_m);
      reported = reported * ExpSE3(xi);
    }
    s.T_odom_lidar = reported;
    s.latency_s = p.latency_mean_s + lat.Uniform(-p.latency_jitter_s, p.latency_jitter_s);
    s.degraded = deg != nullptr;
    if (deg && deg->kind == LidarDegradation::Kind::kDropout) continue;
    out.push_back(s);
  }
  return out;
}

}  // namespace roamer::sim
