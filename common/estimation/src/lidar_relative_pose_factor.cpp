#include "roamer/estimation/lidar_relative_pose_factor.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

namespace {
using RowMat67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;

// Barfoot's Q(φ, ρ) block of the SE(3) left Jacobian [[J_l, 0]; [Q, J_l]] ([rot; trans]).
Mat3 BarfootQ(const Vec3& phi, const Vec3& rho) {
  const double t2 = phi.squaredNorm();
  double c1, c2, c3;
  if (t2 < 1e-6) {  // series to O(θ⁴); the terms they multiply are O(θ) or smaller
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double t = std::sqrt(t2);
    const double s = std::sin(t), c = std::cos(t);
    c1 = (t - s) / (t2 * t);
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * t - 3.0 * s + t * c) / (2.0 * t2 * t2 * t);
  }
  const Mat3 P = Skew(phi), R = Skew(rho);
  const Mat3 PR = P * R, RP = R * P, PRP = P * R * P;
  return 0.5 * R + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - 3.0 * PRP) +
         c3 * (PRP * P + P * PRP);
}

}  // namespace

Mat6 PoseTangentToSe3(const Mat3& R) {
  Mat6 M = Mat6::Zero();
  M.block<3, 3>(0, kPoseRot).setIdentity();
  M.block<3, 3>(3, kPosePos) = R.transpose();
  return M;
}

Mat6 RightJacobianInverseSE3(const Vec6& xi) {
  // J_r(ξ) = J_l(−ξ) = [[J_r(φ), 0]; [Q(−φ, −ρ), J_r(φ)]]; invert the block-triangular matrix.
  const Vec3 phi = xi.head<3>(), rho = xi.tail<3>();
  const Mat3 Jinv = RightJacobianInverseSO3(phi);
  const Mat3 Q = BarfootQ(-phi, -rho);
  Mat6 J = Mat6::Zero();
  J.block<3, 3>(0, 0) = Jinv;
  J.block<3, 3>(3, 3) = Jinv;
  J.block<3, 3>(3, 0) = -Jinv * Q * Jinv;
  return J;
}

Result<Mat6> SqrtInformation6(const Mat6& covariance) {
  if (!covariance.allFinite()) return Result<Mat6>::Error("covariance has non-finite entries");
  if ((covariance - covariance.transpose()).norm() > 1e-9 * (1.0 + covariance.norm())) {
    return Result<Mat6>::Error("covariance is not symmetric");
  }
  const Eigen::LLT<Mat6> llt(covariance);
  if (llt.info() != Eigen::Success) {
    return Result<Mat6>::Error("covariance is not positive definite");
  }
  const Mat6 S = llt.matrixL().solve(Mat6::Identity());
  if (!S.allFinite()) return Result<Mat6>::Error("covariance is numerically singular");
  return Result<Mat6>::Ok(S);
}

Result<std::unique_ptr<LidarRelativePoseFactor>> LidarRelativePoseFactor::Create(
    const Pose3& T_prev_curr, const Mat6& covariance_rot_trans) {
  using R = Result<std::unique_ptr<LidarRelativePoseFactor>>;
  if (!T_prev_curr.R.allFinite() || !T_prev_curr.p.allFinite()) {
    return R::Error("LiDAR relative pose has non-finite entries");
  }
  Result<Mat6> S = SqrtInformation6(covariance_rot_trans);
  if (!S) return R::Error("LiDAR relative pose: " + S.reason);
  return R::Ok(std::unique_ptr<LidarRelativePoseFactor>(
      new LidarRelativePoseFactor({NormalizeRotation(T_prev_curr.R), T_prev_curr.p}, *S)));
}

bool LidarRelativePoseFactor::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const Pose3 Ti = PoseFromBlock(parameters[0]);
  const Pose3 Tj = PoseFromBlock(parameters[1]);
  const Pose3 E = T_meas_inv_ * Ti.Inverse() * Tj;
  const Vec6 r = LogSE3(E);
  Eigen::Map<Vec6>{residuals} = sqrt_info_ * r;
  if (jacobians == nullptr) return true;
  const Mat6 Jr_inv = RightJacobianInverseSE3(r);
  if (jacobians[0] != nullptr) {
    RowMat67 J = RowMat67::Zero();
    J.leftCols<6>() = -sqrt_info_ * Jr_inv * AdjointSE3(Tj.Inverse() * Ti) * PoseTangentToSe3(Ti.R);
    Eigen::Map<RowMat67>{jacobians[0]} = J;
  }
  if (jacobians[1] != nullptr) {
    RowMat67 J = RowMat67::Zero();
    J.leftCols<6>() = sqrt_info_ * Jr_inv * PoseTangentToSe3(Tj.R);
    Eigen::Map<RowMat67>{jacobians[1]} = J;
  }
  return true;
}

}  // namespace roamer::estimation
