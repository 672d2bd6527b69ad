#include "roamer/estimation/imu_preintegration.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace roamer::estimation {

namespace {
bool Finite(const Vec3& v) { return v.allFinite(); }

Status CheckDensity(const char* name, double value, bool allow_zero) {
  if (!std::isfinite(value) || value < 0.0 || (!allow_zero && value == 0.0)) {
    return Status::Error(std::string("ImuNoiseParams.") + name + " must be " +
                         (allow_zero ? "≥ 0" : "> 0") + " and finite, got " +
                         std::to_string(value));
  }
  return Status::Ok();
}

// Variance used instead of 0 when a preintegration spans no time (keeps S finite).
constexpr double kMinVariance = 1e-16;
}  // namespace

Status ImuNoiseParams::Validate() const {
  if (Status s = CheckDensity("gyro_noise_density", gyro_noise_density, false); !s) return s;
  if (Status s = CheckDensity("accel_noise_density", accel_noise_density, false); !s) return s;
  if (Status s = CheckDensity("gyro_random_walk", gyro_random_walk, false); !s) return s;
  if (Status s = CheckDensity("accel_random_walk", accel_random_walk, false); !s) return s;
  return CheckDensity("integration_noise_density", integration_noise_density, true);
}

ImuPreintegration::ImuPreintegration(const Vec3& ba_lin, const Vec3& bg_lin,
                                     const ImuNoiseParams& noise, Keep keep)
    : ba_lin_(ba_lin), bg_lin_(bg_lin), noise_(noise), keep_(keep) {
  Reset();
}

void ImuPreintegration::Reset() {
  dt_s_ = 0.0;
  dR_.setIdentity();
  dv_.setZero();
  dp_.setZero();
  cov_.setZero();
  dR_dbg_.setZero();
  dv_dba_.setZero();
  dv_dbg_.setZero();
  dp_dba_.setZero();
  dp_dbg_.setZero();
  if (keep_ == Keep::kAll) {
    UpdateSqrtInformation();
  } else {
    sqrt_info_.setZero();
  }
}

bool ImuPreintegration::StepAndKeep(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !Finite(accel_mps2) || !Finite(gyro_radps)) {
    ++rejected_;
    return false;
  }
  Step(accel_mps2, gyro_radps, dt_s);
  if (keep_ == Keep::kAll) samples_.push_back({accel_mps2, gyro_radps, dt_s});
  return true;
}

void ImuPreintegration::Integrate(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt_s) {
  if (StepAndKeep(accel_mps2, gyro_radps, dt_s) && keep_ == Keep::kAll) UpdateSqrtInformation();
}

void ImuPreintegration::Integrate(const std::vector<ImuIntegrationSample>& samples) {
  bool stepped = false;
  for (const ImuIntegrationSample& s : samples) stepped |= StepAndKeep(s.accel_mps2, s.gyro_radps, s.dt_s);
  if (stepped && keep_ == Keep::kAll) UpdateSqrtInformation();
}

void ImuPreintegration::Repropagate(const Vec3& ba, const Vec3& bg) {
  assert(keep_ == Keep::kAll && "a kDeltasOnly preintegration keeps no samples to repropagate");
  ba_lin_ = ba;
  bg_lin_ = bg;
  Reset();
  for (const ImuIntegrationSample& s : samples_) Step(s.accel_mps2, s.gyro_radps, s.dt_s);
  UpdateSqrtInformation();
}

bool ImuPreintegration::ShouldRepropagate(const Vec3& ba, const Vec3& bg, double ba_threshold_mps2,
                                          double bg_threshold_radps) const {
  return (ba - ba_lin_).norm() > ba_threshold_mps2 || (bg - bg_lin_).norm() > bg_threshold_radps;
}

void ImuPreintegration::Step(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt) {
  const Vec3 a = accel_mps2 - ba_lin_;
  const Vec3 w = gyro_radps - bg_lin_;
  const Vec3 phi = w * dt;
  const Mat3 dR_step = ExpSO3(phi);  // ΔR_{k,k+1}
  const Mat3 Jr = RightJacobianSO3(phi);
  const Mat3 a_hat = Skew(a);
  const double dt2 = dt * dt;

  // Covariance (Forster eq. 62-63), on the values at k.
  Mat9 A = Mat9::Identity();
  A.block<3, 3>(0, 0) = dR_step.transpose();
  A.block<3, 3>(3, 0) = -dR_ * a_hat * dt;
  A.block<3, 3>(6, 0) = -0.5 * dR_ * a_hat * dt2;
  A.block<3, 3>(6, 3) = Mat3::Identity() * dt;
  Eigen::Matrix<double, 9, 6> B = Eigen::Matrix<double, 9, 6>::Zero();
  B.block<3, 3>(0, 0) = Jr * dt;
  B.block<3, 3>(3, 3) = dR_ * dt;
  B.block<3, 3>(6, 3) = 0.5 * dR_ * dt2;
  Eigen::Matrix<double, 6, 1> noise_var;
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double var_a = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  noise_var << var_g, var_g, var_g, var_a, var_a, var_a;
  cov_ = A * cov_ * A.transpose() + B * noise_var.asDiagonal() * B.transpose();
  cov_.block<3, 3>(6, 6) +=
      Mat3::Identity() * (noise_.integration_noise_density * noise_.integration_noise_density * dt);

  // Bias Jacobians (Forster App. B), all right-hand sides at k.
  dp_dba_ += dv_dba_ * dt - 0.5 * dR_ * dt2;
  dp_dbg_ += dv_dbg_ * dt - 0.5 * dR_ * a_hat * dR_dbg_ * dt2;
  dv_dba_ -= dR_ * dt;
  dv_dbg_ -= dR_ * a_hat * dR_dbg_ * dt;
  dR_dbg_ = dR_step.transpose() * dR_dbg_ - Jr * dt;

  // Deltas (Forster eq. 38).
  dp_ += dv_ * dt + 0.5 * dR_ * a * dt2;
  dv_ += dR_ * a * dt;
  dR_ = NormalizeRotation(dR_ * dR_step);
  dt_s_ += dt;
}

void ImuPreintegration::UpdateSqrtInformation() {
  sqrt_info_.setZero();
  Mat9 cov = cov_;
  cov.diagonal() = cov.diagonal().cwiseMax(kMinVariance);
  cov = 0.5 * (cov + cov.transpose());
  const Eigen::LLT<Mat9> llt(cov);
  if (llt.info() == Eigen::Success) {
    sqrt_info_.topLeftCorner<9, 9>() =
        llt.matrixL().solve(Mat9::Identity());  // S = L⁻¹: SᵀS = L⁻ᵀL⁻¹ = Σ⁻¹
  } else {
    // Not reachable for Σ built as above unless the inputs were extreme; fall back to the
    // diagonal so the factor still has a finite, conservative weight.
    sqrt_info_.topLeftCorner<9, 9>().diagonal() = cov.diagonal().cwiseSqrt().cwiseInverse();
  }
  const double var_ba =
      std::max(noise_.accel_random_walk * noise_.accel_random_walk * dt_s_, kMinVariance);
  const double var_bg =
      std::max(noise_.gyro_random_walk * noise_.gyro_random_walk * dt_s_, kMinVariance);
  sqrt_info_.block<3, 3>(9, 9).diagonal().setConstant(1.0 / std::sqrt(var_ba));
  sqrt_info_.block<3, 3>(12, 12).diagonal().setConstant(1.0 / std::sqrt(var_bg));
}

Mat3 ImuPreintegration::CorrectedDeltaR(const Vec3& bg) const {
  return dR_ * ExpSO3(dR_dbg_ * (bg - bg_lin_));
}

Vec3 ImuPreintegration::CorrectedDeltaV(const Vec3& ba, const Vec3& bg) const {
  return dv_ + dv_dba_ * (ba - ba_lin_) + dv_dbg_ * (bg - bg_lin_);
}

Vec3 ImuPreintegration::CorrectedDeltaP(const Vec3& ba, const Vec3& bg) const {
  return dp_ + dp_dba_ * (ba - ba_lin_) + dp_dbg_ * (bg - bg_lin_);
}

ImuPartialDelta ImuPartialDelta::From(const ImuPreintegration& pre) {
  ImuPartialDelta d;
  d.dt_s = pre.dt_s();
  d.dR = pre.dR();
  d.dv = pre.dv();
  d.dR_dbg = pre.dR_dbg();
  d.dv_dba = pre.dv_dba();
  d.dv_dbg = pre.dv_dbg();
  d.ba_lin = pre.ba_lin();
  d.bg_lin = pre.bg_lin();
  d.cov_rot_vel = pre.covariance().topLeftCorner<6, 6>();
  return d;
}

}  // namespace roamer::estimation
