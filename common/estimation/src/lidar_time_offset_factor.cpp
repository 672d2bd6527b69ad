#include "roamer/estimation/lidar_time_offset_factor.h"

#include <cmath>

#include "roamer/estimation/lidar_relative_pose_factor.h"
#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

namespace {
using RowMat67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;
using RowMat63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;

}  // namespace

Result<std::unique_ptr<LidarTimeOffsetFactor>> LidarTimeOffsetFactor::Create(const Pose3& T_prev_curr,
                                                                             const Mat6& covariance_rot_trans,
                                                                             double interval_s) {
  using R = Result<std::unique_ptr<LidarTimeOffsetFactor>>;
  if (!T_prev_curr.R.allFinite() || !T_prev_curr.p.allFinite())
    return R::Error("LiDAR relative pose has non-finite entries");
  if (!(interval_s > 0.0) || !std::isfinite(interval_s)) return R::Error("LiDAR interval must be > 0");
  Result<Mat6> S = SqrtInformation6(covariance_rot_trans);
  if (!S) return R::Error("LiDAR relative pose: " + S.reason);
  const Mat3 Rm = NormalizeRotation(T_prev_curr.R);
  const Vec3 omega = LogSO3(Rm) / interval_s;
  return R::Ok(std::unique_ptr<LidarTimeOffsetFactor>(new LidarTimeOffsetFactor({Rm, T_prev_curr.p}, *S, omega)));
}

bool LidarTimeOffsetFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Pose3 Ta = PoseFromBlock(parameters[0]);
  const Eigen::Map<const Vec3> va(parameters[1]);
  const Pose3 Tb = PoseFromBlock(parameters[2]);
  const Eigen::Map<const Vec3> vb(parameters[3]);
  const double td = parameters[4][0];
  const Mat3 back = ExpSO3(-omega_ * td);
  const Pose3 Ta_s{Ta.R * back, Ta.p - va * td};
  const Pose3 Tb_s{Tb.R * back, Tb.p - vb * td};
  const Pose3 E = T_meas_inv_ * Ta_s.Inverse() * Tb_s;
  const Vec6 r = LogSE3(E);
  Eigen::Map<Vec6>{residuals} = sqrt_info_ * r;
  if (jacobians == nullptr) return true;
  const Mat6 Jr_inv = RightJacobianInverseSE3(r);
  const Mat6 Ga = -sqrt_info_ * Jr_inv * AdjointSE3(Tb_s.Inverse() * Ta_s) * PoseTangentToSe3(Ta_s.R);
  const Mat6 Gb = sqrt_info_ * Jr_inv * PoseTangentToSe3(Tb_s.R);
  const Mat3 C = ExpSO3(omega_ * td);
  if (jacobians[0] != nullptr) {
    RowMat67 J = RowMat67::Zero();
    J.middleCols<3>(kPosePos) = Ga.middleCols<3>(kPosePos);
    J.middleCols<3>(kPoseRot) = Ga.middleCols<3>(kPoseRot) * C;
    Eigen::Map<RowMat67>{jacobians[0]} = J;
  }
  if (jacobians[1] != nullptr) Eigen::Map<RowMat63>{jacobians[1]} = -td * Ga.middleCols<3>(kPosePos);
  if (jacobians[2] != nullptr) {
    RowMat67 J = RowMat67::Zero();
    J.middleCols<3>(kPosePos) = Gb.middleCols<3>(kPosePos);
    J.middleCols<3>(kPoseRot) = Gb.middleCols<3>(kPoseRot) * C;
    Eigen::Map<RowMat67>{jacobians[2]} = J;
  }
  if (jacobians[3] != nullptr) Eigen::Map<RowMat63>{jacobians[3]} = -td * Gb.middleCols<3>(kPosePos);
  if (jacobians[4] != nullptr) {
    Eigen::Map<Vec6>{jacobians[4]} =
        -Ga.middleCols<3>(kPosePos) * va - Ga.middleCols<3>(kPoseRot) * omega_ - Gb.middleCols<3>(kPosePos) * vb -
        Gb.middleCols<3>(kPoseRot) * omega_;
  }
  return true;
}

}  // namespace roamer::estimation
