// PosePriorFactor and VelocityBiasPriorFactor (one translation unit: both are small).
#include <Eigen/Cholesky>

#include "roamer/estimation/lidar_relative_pose_factor.h"  // SqrtInformation6
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/pose_prior_factor.h"
#include "roamer/estimation/velocity_bias_prior_factor.h"

namespace roamer::estimation {

Result<std::unique_ptr<PosePriorFactor>> PosePriorFactor::Create(const Pose3& T_world_imu_prior,
                                                                 const Mat6& covariance_rot_pos) {
  using R = Result<std::unique_ptr<PosePriorFactor>>;
  if (!T_world_imu_prior.R.allFinite() || !T_world_imu_prior.p.allFinite()) {
    return R::Error("pose prior has non-finite entries");
  }
  Result<Mat6> S = SqrtInformation6(covariance_rot_pos);
  if (!S) return R::Error("pose prior: " + S.reason);
  return R::Ok(std::unique_ptr<PosePriorFactor>(
      new PosePriorFactor({NormalizeRotation(T_world_imu_prior.R), T_world_imu_prior.p}, *S)));
}

bool PosePriorFactor::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const Pose3 T = PoseFromBlock(parameters[0]);
  Vec6 r;
  r.segment<3>(kPoseRot) = LogSO3(prior_.R.transpose() * T.R);
  r.segment<3>(kPosePos) = T.p - prior_.p;
  Eigen::Map<Vec6>{residuals} = sqrt_info_ * r;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Matrix<double, 6, 7, Eigen::RowMajor> J =
        Eigen::Matrix<double, 6, 7, Eigen::RowMajor>::Zero();
    J.middleCols<3>(kPoseRot) =
        sqrt_info_.middleCols<3>(kPoseRot) * RightJacobianInverseSO3(r.segment<3>(kPoseRot));
    J.middleCols<3>(kPosePos) = sqrt_info_.middleCols<3>(kPosePos);
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>>{jacobians[0]} = J;
  }
  return true;
}

bool GaugeAnchorFactor::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const Pose3 T = PoseFromBlock(parameters[0]);
  const Vec3 phi = LogSO3(T.R * anchor_.R.transpose());
  Eigen::Map<Eigen::Vector4d> r(residuals);
  r.head<3>() = inv_sigma_p_ * (T.p - anchor_.p);
  r[3] = inv_sigma_yaw_ * phi.z();
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 4, 7, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J.block<3, 3>(0, kPosePos) = inv_sigma_p_ * Mat3::Identity();
    J.block<1, 3>(3, kPoseRot) = inv_sigma_yaw_ * (LeftJacobianInverseSO3(phi) * T.R).row(2);
  }
  return true;
}

Result<std::unique_ptr<TiltPriorFactor>> TiltPriorFactor::Create(const Mat3& R_world_imu_prior,
                                                                 const Eigen::Matrix2d& covariance_world_xy) {
  using R = Result<std::unique_ptr<TiltPriorFactor>>;
  if (!R_world_imu_prior.allFinite() || !covariance_world_xy.allFinite()) {
    return R::Error("tilt prior has non-finite entries");
  }
  if (std::abs(covariance_world_xy(0, 1) - covariance_world_xy(1, 0)) >
      1e-9 * (1.0 + covariance_world_xy.norm())) {
    return R::Error("tilt prior: covariance is not symmetric");
  }
  const Eigen::LLT<Eigen::Matrix2d> llt(covariance_world_xy);
  if (llt.info() != Eigen::Success) return R::Error("tilt prior: covariance is not positive definite");
  const Eigen::Matrix2d S = llt.matrixL().solve(Eigen::Matrix2d::Identity());
  return R::Ok(std::unique_ptr<TiltPriorFactor>(new TiltPriorFactor(NormalizeRotation(R_world_imu_prior), S)));
}

Eigen::Matrix2d TiltPriorFactor::WorldTiltCovariance(const Mat3& R_world_imu, const Mat3& cov_rot_body) {
  const Mat3 w = R_world_imu * cov_rot_body * R_world_imu.transpose();
  return 0.5 * (w.topLeftCorner<2, 2>() + w.topLeftCorner<2, 2>().transpose());
}

bool TiltPriorFactor::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const Pose3 T = PoseFromBlock(parameters[0]);
  const Vec3 phi = LogSO3(T.R * R0_.transpose());
  Eigen::Map<Eigen::Vector2d>{residuals} = S_ * phi.head<2>();
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J.block<2, 3>(0, kPoseRot) = S_ * (LeftJacobianInverseSO3(phi) * T.R).topRows<2>();
  }
  return true;
}

Result<std::unique_ptr<VelocityBiasPriorFactor>> VelocityBiasPriorFactor::Create(
    const Vec3& v_world_prior_mps, const Vec3& accel_bias_prior_mps2,
    const Vec3& gyro_bias_prior_radps, const Mat9x9& covariance) {
  using R = Result<std::unique_ptr<VelocityBiasPriorFactor>>;
  Vec9 prior;
  prior << v_world_prior_mps, accel_bias_prior_mps2, gyro_bias_prior_radps;
  if (!prior.allFinite() || !covariance.allFinite()) {
    return R::Error("velocity/bias prior has non-finite entries");
  }
  if ((covariance - covariance.transpose()).norm() > 1e-9 * (1.0 + covariance.norm())) {
    return R::Error("velocity/bias prior: covariance is not symmetric");
  }
  const Eigen::LLT<Mat9x9> llt(covariance);
  if (llt.info() != Eigen::Success) {
    return R::Error("velocity/bias prior: covariance is not positive definite");
  }
  const Mat9x9 S = llt.matrixL().solve(Mat9x9::Identity());
  return R::Ok(std::unique_ptr<VelocityBiasPriorFactor>(new VelocityBiasPriorFactor(prior, S)));
}

bool VelocityBiasPriorFactor::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  Vec9 x;
  x << Eigen::Map<const Vec3>(parameters[0]), Eigen::Map<const Vec6>(parameters[1]);
  Eigen::Map<Vec9>{residuals} = sqrt_info_ * (x - prior_);
  if (jacobians != nullptr) {
    if (jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 9, 3, Eigen::RowMajor>>{jacobians[0]} =
          sqrt_info_.leftCols<3>();
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 9, 6, Eigen::RowMajor>>{jacobians[1]} =
          sqrt_info_.rightCols<6>();
    }
  }
  return true;
}

}  // namespace roamer::estimation
