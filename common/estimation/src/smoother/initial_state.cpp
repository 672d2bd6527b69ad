#include "initial_state.h"

#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"
#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

namespace {

/// Diagonal pose covariance over [δθ; δp]: position, roll/pitch, yaw sigmas.
Mat6 DiagonalPoseCov(double position_sigma_m, double tilt_sigma_rad, double yaw_sigma_rad) {
  Mat6 c = Mat6::Zero();
  c(kPoseRot, kPoseRot) = c(kPoseRot + 1, kPoseRot + 1) = std::pow(tilt_sigma_rad, 2);
  c(kPoseRot + 2, kPoseRot + 2) = std::pow(yaw_sigma_rad, 2);
  c.block<3, 3>(kPosePos, kPosePos).diagonal().setConstant(std::pow(position_sigma_m, 2));
  return c;
}

/// Diagonal bias covariance over [b_a; b_g].
Mat6 DiagonalBiasCov(double accel_sigma_mps2, double gyro_sigma_radps) {
  Mat6 c = Mat6::Zero();
  c.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(accel_sigma_mps2, 2));
  c.bottomRightCorner<3, 3>().diagonal().setConstant(std::pow(gyro_sigma_radps, 2));
  return c;
}

}  // namespace

InitialState StartFromStandstill(const InitialEstimate& e, const SmootherParams& p) {
  InitialState s;
  s.origin = InitialState::Origin::kStandstill;
  s.stamp_ns = e.stamp_ns;
  s.gravity_mps2 = e.gravity_mps2;
  s.T_world_imu.R = e.R_world_imu;
  s.gyro_bias_radps = e.gyro_bias_radps;
  s.pose_cov = DiagonalPoseCov(p.prior_position_sigma_m, p.prior_roll_pitch_sigma_rad, p.prior_yaw_sigma_rad);
  s.vel_cov_world = Mat3::Identity() * std::pow(p.prior_velocity_sigma_mps, 2);
  s.bias_cov = DiagonalBiasCov(p.prior_accel_bias_sigma_mps2, p.prior_gyro_bias_sigma_radps);
  return s;
}

InitialState StartInMotion(const InMotionEstimate& e, const SmootherParams& p) {
  const InMotionInitParams& P = p.init.in_motion;
  InitialState s;
  s.origin = InitialState::Origin::kInMotion;
  s.stamp_ns = e.stamp_ns;
  s.gravity_mps2 = P.gravity_mps2;
  s.T_world_imu.R = e.R_world_imu;
  // A new frame: position and yaw are 0 by definition.
  s.pose_cov = DiagonalPoseCov(p.prior_position_sigma_m, P.tilt_sigma_rad, p.prior_yaw_sigma_rad);
  const Mat3 vc_imu = e.v_cov_imu + Mat3::Identity() * std::pow(P.velocity_sigma_mps, 2);
  s.v_world_mps = e.R_world_imu * e.v_imu_mps;
  s.vel_cov_world = e.R_world_imu * vc_imu * e.R_world_imu.transpose();
  s.bias_cov = DiagonalBiasCov(p.prior_accel_bias_sigma_mps2, P.gyro_bias_sigma_radps);
  return s;
}

std::optional<InitialState> StartFromPrior(const EstimatorState& prior, const SmootherImuBuffer& imu,
                                           const SmootherParams& params) {
  if (imu.empty() || imu.back_ns() < prior.stamp_ns) return std::nullopt;  // wait for IMU
  int64_t t = prior.stamp_ns;
  EstimatorState p = prior;
  if (imu.front_ns() > prior.stamp_ns) {
    t = imu.front_ns();
    const double gap_s = NsToSeconds(t - prior.stamp_ns);
    p.T_world_imu.p += prior.v_world_mps * gap_s;
    p.pose_covariance_rot_pos.block<3, 3>(kPosePos, kPosePos) +=
        Mat3::Identity() * std::pow(prior.v_world_mps.norm() * gap_s + 0.5 * 3.0 * gap_s * gap_s, 2);
    p.velocity_covariance_world += Mat3::Identity() * std::pow(3.0 * gap_s, 2);  // ≤ 3 m/s² unknown
  }
  const double k = params.restart_covariance_inflation;
  InitialState s;
  s.origin = InitialState::Origin::kPrior;
  s.stamp_ns = t;
  s.gravity_mps2 = prior.gravity_mps2;
  s.T_world_imu = p.T_world_imu;
  s.v_world_mps = p.v_world_mps;
  s.accel_bias_mps2 = p.accel_bias_mps2;
  s.gyro_bias_radps = p.gyro_bias_radps;
  Mat6 pc = p.pose_covariance_rot_pos * k;
  // Floors so a (too) confident prior cannot lock the restart: 1e-6 rad², 1e-4 m².
  for (int i = 0; i < 3; ++i) {
    pc(kPoseRot + i, kPoseRot + i) = std::max(pc(kPoseRot + i, kPoseRot + i), 1e-6);
    pc(kPosePos + i, kPosePos + i) = std::max(pc(kPosePos + i, kPosePos + i), 1e-4);
  }
  s.pose_cov = pc;
  Mat3 vc = p.velocity_covariance_world * k;
  for (int i = 0; i < 3; ++i) vc(i, i) = std::max(vc(i, i), 1e-4);
  s.vel_cov_world = vc;
  s.bias_cov = DiagonalBiasCov(params.prior_accel_bias_sigma_mps2, 10 * params.prior_gyro_bias_sigma_radps);
  return s;
}

}  // namespace roamer::estimation
