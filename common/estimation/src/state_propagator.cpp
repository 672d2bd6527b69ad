#include "roamer/estimation/state_propagator.h"

namespace roamer::estimation {

void StatePropagator::Reset(const EstimatorState& s) {
  state_ = s;
  P_.setZero();
  P_.topLeftCorner<6, 6>() = s.pose_covariance_rot_pos;
  P_.bottomRightCorner<3, 3>() = s.velocity_covariance_world;
}

void StatePropagator::Integrate(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt_s) {
  if (!(dt_s > 0.0)) return;
  const Vec3 f = accel_mps2 - state_.accel_bias_mps2;
  const Vec3 w = gyro_radps - state_.gyro_bias_radps;
  const Vec3 g(0.0, 0.0, -state_.gravity_mps2);
  const Mat3& R = state_.T_world_imu.R;
  // Specific force rotated with the mid-interval attitude (second order in ω·dt).
  const Vec3 a_world = R * ExpSO3(0.5 * dt_s * w) * f + g;
  // Error-state transition before the nominal update (uses R at the start of the interval).
  Mat9 F = Mat9::Identity();
  const Vec3 dtheta = w * dt_s;
  F.block<3, 3>(0, 0) = ExpSO3(-dtheta);
  F.block<3, 3>(3, 0) = -0.5 * dt_s * dt_s * R * Skew(f);
  F.block<3, 3>(3, 6) = Mat3::Identity() * dt_s;
  F.block<3, 3>(6, 0) = -dt_s * R * Skew(f);
  Mat9 Q = Mat9::Zero();
  const double sg2 = noise_.gyro_noise_density * noise_.gyro_noise_density;
  const double sa2 = noise_.accel_noise_density * noise_.accel_noise_density;
  const Mat3 Jr = RightJacobianSO3(dtheta);
  Q.block<3, 3>(0, 0) = Jr * Jr.transpose() * sg2 * dt_s;  // density² · dt = variance per step
  Q.block<3, 3>(6, 6) = Mat3::Identity() * sa2 * dt_s;
  Q.block<3, 3>(3, 3) = Mat3::Identity() * sa2 * dt_s * dt_s * dt_s / 3.0;
  P_ = F * P_ * F.transpose() + Q;

  state_.T_world_imu.p += state_.v_world_mps * dt_s + 0.5 * a_world * dt_s * dt_s;
  state_.v_world_mps += a_world * dt_s;
  state_.T_world_imu.R = NormalizeRotation(R * ExpSO3(dtheta));
  state_.omega_imu_radps = w;
}

EstimatorState StatePropagator::state() const {
  EstimatorState s = state_;
  s.pose_covariance_rot_pos = P_.topLeftCorner<6, 6>();
  s.velocity_covariance_world = P_.bottomRightCorner<3, 3>();
  return s;
}

}  // namespace roamer::estimation
