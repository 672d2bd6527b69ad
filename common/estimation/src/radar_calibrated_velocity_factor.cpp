#include "roamer/estimation/radar_calibrated_velocity_factor.h"

#include <cmath>

#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

RadarCalibratedVelocityFactor::RadarCalibratedVelocityFactor(const Vec3& c_radar, double z_mps,
                                                             const RadarFactorContext& ctx, const Vec3& accel_mps2,
                                                             const Vec3& gyro_mean_radps)
    : c_radar_(c_radar),
      z_mps_(z_mps),
      R_radar_imu_(ctx.T_imu_radar.R.transpose()),
      p_imu_radar_(ctx.T_imu_radar.p),
      gyro_radps_(ctx.gyro_radps),
      accel_mps2_(accel_mps2),
      gyro_mean_radps_(gyro_mean_radps),
      partial_(ctx.partial),
      g_world_(0.0, 0.0, -ctx.gravity_mps2),
      // σ as the uncalibrated factor's (at the nominal mounting; δφ changes it to second order).
      sigma_mps_(RadarFactorSigma(c_radar, ctx)) {}

bool RadarCalibratedVelocityFactor::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  const Eigen::Map<const Quat> q_i(parameters[0] + 3);
  const Mat3 Ri = q_i.normalized().toRotationMatrix();
  const Eigen::Map<const Vec3> v_i(parameters[1]);
  const Eigen::Map<const Vec3> ba(parameters[2]);
  const Eigen::Map<const Vec3> bg(parameters[2] + 3);
  const double td_s = parameters[3][0];
  const Eigen::Map<const Vec3> dphi(parameters[4]);

  const ImuPartialDelta& d = partial_;
  const Vec3 dba = ba - d.ba_lin, dbg = bg - d.bg_lin;
  const Vec3 phi_b = d.dR_dbg * dbg;
  const Mat3 dR = d.dR * ExpSO3(phi_b);
  const Vec3 dv = d.dv + d.dv_dba * dba + d.dv_dbg * dbg;
  const Vec3 w = v_i + g_world_ * d.dt_s;
  const Vec3 Riw = Ri.transpose() * w;
  const Vec3 Rig = Ri.transpose() * g_world_;
  const Vec3 y = dR.transpose() * (Riw + dv);  // v_I(t)
  const Vec3 g_imu = dR.transpose() * Rig;      // R(t)ᵀ g_w
  const Vec3 w_c = gyro_radps_ - bg;        // lever arm: the rate at t
  const Vec3 w_m = gyro_mean_radps_ - bg;   // offset term: the mean rate before t
  const Vec3 a_c = accel_mps2_ - ba;
  const Vec3 v_dot = a_c + g_imu - w_m.cross(y);  // d/dt v_I at t
  const Vec3 v_s = y - td_s * v_dot;              // v_I(t − δt)
  const Vec3 u = v_s + w_c.cross(p_imu_radar_);
  const Mat3 E = ExpSO3(dphi);
  const Mat3 Q = E.transpose() * R_radar_imu_;
  const Vec3 m = Q * u;  // v_R
  const double inv_sigma = 1.0 / sigma_mps_;
  residuals[0] = (c_radar_.dot(m) - z_mps_) * inv_sigma;
  if (jacobians == nullptr) return true;

  const Eigen::RowVector3d b = inv_sigma * c_radar_.transpose() * Q;
  const Mat3 M = Mat3::Identity() + td_s * Skew(w_m);
  const Eigen::RowVector3d bM = b * M;
  const Eigen::RowVector3d bM_dRT = bM * dR.transpose();
  const Eigen::RowVector3d b_dRT = b * dR.transpose();
  const Mat3 Jb_dRdbg = RightJacobianSO3(phi_b) * d.dR_dbg;
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 7>> J(jacobians[0]);
    J.setZero();
    J.segment<3>(kPoseRot) = bM_dRT * Skew(Riw) - td_s * b_dRT * Skew(Rig);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 3>>{jacobians[1]} = bM_dRT * Ri.transpose();
  }
  if (jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 6>> J(jacobians[2]);
    J.head<3>() = bM_dRT * d.dv_dba + td_s * b;
    J.tail<3>() = bM * (Skew(y) * Jb_dRdbg) + bM_dRT * d.dv_dbg - td_s * b * (Skew(g_imu) * Jb_dRdbg) +
                  td_s * b * Skew(y) + b * Skew(p_imu_radar_);
  }
  if (jacobians[3] != nullptr) jacobians[3][0] = -b.dot(v_dot);
  if (jacobians[4] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 3>>{jacobians[4]} =
        inv_sigma * c_radar_.transpose() * Skew(m) * RightJacobianSO3(dphi);
  }
  return true;
}

}  // namespace roamer::estimation
