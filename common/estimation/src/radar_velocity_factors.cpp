#include "roamer/estimation/radar_velocity_factors.h"

#include <cmath>

#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

RadarVelocityFactorBase::RadarVelocityFactorBase(const Vec3& c_radar, double z_mps,
                                                 const RadarFactorContext& ctx)
    : c_radar_(c_radar),
      z_mps_(z_mps),
      R_radar_imu_(ctx.T_imu_radar.R.transpose()),
      p_imu_radar_(ctx.T_imu_radar.p),
      gyro_radps_(ctx.gyro_radps),
      partial_(ctx.partial),
      g_world_(0.0, 0.0, -ctx.gravity_mps2),
      sigma_mps_(RadarFactorSigma(c_radar, ctx)) {}

double RadarFactorSigma(const Vec3& c_radar, const RadarFactorContext& ctx) {
  double var = ctx.sigma_mps * ctx.sigma_mps;
  if (ctx.add_partial_variance) {
    const Mat3 R_radar_imu = ctx.T_imu_radar.R.transpose();
    const Eigen::RowVector3d a = c_radar.transpose() * R_radar_imu;
    Eigen::Matrix<double, 1, 6> Jn;
    Jn.head<3>() = a * Skew(ctx.v_imu_mps_for_noise);
    Jn.tail<3>() = a * ctx.partial.dR.transpose();
    var += (Jn * ctx.partial.cov_rot_vel * Jn.transpose())(0, 0);
  }
  return std::sqrt(var);
}

bool RadarVelocityFactorBase::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const Eigen::Map<const Quat> q_i(parameters[0] + 3);
  const Mat3 Ri = q_i.normalized().toRotationMatrix();
  const Eigen::Map<const Vec3> v_i(parameters[1]);
  const Eigen::Map<const Vec3> ba(parameters[2]);
  const Eigen::Map<const Vec3> bg(parameters[2] + 3);

  const ImuPartialDelta& d = partial_;
  const Vec3 dba = ba - d.ba_lin, dbg = bg - d.bg_lin;
  const Vec3 phi_b = d.dR_dbg * dbg;
  const Mat3 dR = d.dR * ExpSO3(phi_b);
  const Vec3 dv = d.dv + d.dv_dba * dba + d.dv_dbg * dbg;
  const Vec3 w = v_i + g_world_ * d.dt_s;
  const Vec3 Riw = Ri.transpose() * w;
  const Vec3 y = dR.transpose() * (Riw + dv);  // v_I(t)
  const Vec3 v_R = R_radar_imu_ * (y + (gyro_radps_ - bg).cross(p_imu_radar_));
  const double inv_sigma = 1.0 / sigma_mps_;
  residuals[0] = (c_radar_.dot(v_R) - z_mps_) * inv_sigma;
  if (jacobians == nullptr) return true;

  const Eigen::RowVector3d a = inv_sigma * c_radar_.transpose() * R_radar_imu_;
  const Eigen::RowVector3d a_dRT = a * dR.transpose();
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 7>> J(jacobians[0]);
    J.setZero();
    J.segment<3>(kPoseRot) = a_dRT * Skew(Riw);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 3>>{jacobians[1]} = a_dRT * Ri.transpose();
  }
  if (jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 6>> J(jacobians[2]);
    J.head<3>() = a_dRT * d.dv_dba;
    J.tail<3>() = a * (Skew(y) * RightJacobianSO3(phi_b) * d.dR_dbg) + a_dRT * d.dv_dbg +
                  a * Skew(p_imu_radar_);
  }
  return true;
}

}  // namespace roamer::estimation
