#include "roamer/estimation/imu_factor.h"

#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

namespace {
template <int Cols>
using RowJ = Eigen::Matrix<double, 15, Cols, Eigen::RowMajor>;

// S·J exploiting S = blockdiag(S₉ (lower triangular), diag₆) (imu_preintegration.h); 4× fewer
// flops than the dense 15×15 product.
template <int Cols>
void Weight(const Mat15& S, const RowJ<Cols>& J, double* out) {
  Eigen::Map<RowJ<Cols>> W(out);
  W.template topRows<9>().noalias() =
      S.topLeftCorner<9, 9>().triangularView<Eigen::Lower>() * J.template topRows<9>();
  W.template bottomRows<6>().noalias() =
      S.bottomRightCorner<6, 6>().diagonal().asDiagonal() * J.template bottomRows<6>();
}
}  // namespace

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const Pose3 Ti = PoseFromBlock(parameters[0]);
  const Eigen::Map<const Vec3> vi(parameters[1]);
  const Eigen::Map<const Vec3> bai(parameters[2]);
  const Eigen::Map<const Vec3> bgi(parameters[2] + 3);
  const Pose3 Tj = PoseFromBlock(parameters[3]);
  const Eigen::Map<const Vec3> vj(parameters[4]);
  const Eigen::Map<const Vec3> baj(parameters[5]);
  const Eigen::Map<const Vec3> bgj(parameters[5] + 3);

  const ImuPreintegration& pre = *pre_;
  const double dt = pre.dt_s();
  const Vec3 g_w(0.0, 0.0, -gravity_mps2_);
  const Vec3 dbg = bgi - pre.bg_lin();
  const Mat3 dR_corr = pre.CorrectedDeltaR(bgi);
  const Vec3 dv_corr = pre.CorrectedDeltaV(bai, bgi);
  const Vec3 dp_corr = pre.CorrectedDeltaP(bai, bgi);
  const Mat3 RiT = Ti.R.transpose();

  const Mat3 E = dR_corr.transpose() * RiT * Tj.R;
  const Vec3 r_R = LogSO3(E);
  const Vec3 v_term = RiT * (vj - vi - g_w * dt);
  const Vec3 p_term = RiT * (Tj.p - Ti.p - vi * dt - 0.5 * g_w * dt * dt);

  Eigen::Matrix<double, 15, 1> r;
  r.segment<3>(0) = r_R;
  r.segment<3>(3) = v_term - dv_corr;
  r.segment<3>(6) = p_term - dp_corr;
  r.segment<3>(9) = baj - bai;
  r.segment<3>(12) = bgj - bgi;
  const Mat15& S = pre.sqrt_information();
  Eigen::Map<Eigen::Matrix<double, 15, 1>> res(residuals);
  res.head<9>().noalias() = S.topLeftCorner<9, 9>().triangularView<Eigen::Lower>() * r.head<9>();
  res.tail<6>() = S.bottomRightCorner<6, 6>().diagonal().cwiseProduct(r.tail<6>());

  if (jacobians == nullptr) return true;
  const Mat3 Jr_inv = RightJacobianInverseSO3(r_R);

  if (jacobians[0] != nullptr) {  // pose_i
    RowJ<7> J = RowJ<7>::Zero();
    J.block<3, 3>(0, kPoseRot) = -Jr_inv * Tj.R.transpose() * Ti.R;
    J.block<3, 3>(3, kPoseRot) = Skew(v_term);
    J.block<3, 3>(6, kPoseRot) = Skew(p_term);
    J.block<3, 3>(6, kPosePos) = -RiT;
    Weight<7>(S, J, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {  // vel_i
    RowJ<3> J = RowJ<3>::Zero();
    J.block<3, 3>(3, 0) = -RiT;
    J.block<3, 3>(6, 0) = -RiT * dt;
    Weight<3>(S, J, jacobians[1]);
  }
  if (jacobians[2] != nullptr) {  // bias_i
    RowJ<6> J = RowJ<6>::Zero();
    const Mat3 Jb = RightJacobianSO3(pre.dR_dbg() * dbg);
    J.block<3, 3>(0, 3) = -Jr_inv * E.transpose() * Jb * pre.dR_dbg();
    J.block<3, 3>(3, 0) = -pre.dv_dba();
    J.block<3, 3>(3, 3) = -pre.dv_dbg();
    J.block<3, 3>(6, 0) = -pre.dp_dba();
    J.block<3, 3>(6, 3) = -pre.dp_dbg();
    J.block<6, 6>(9, 0) = -Eigen::Matrix<double, 6, 6>::Identity();
    Weight<6>(S, J, jacobians[2]);
  }
  if (jacobians[3] != nullptr) {  // pose_j
    RowJ<7> J = RowJ<7>::Zero();
    J.block<3, 3>(0, kPoseRot) = Jr_inv;
    J.block<3, 3>(6, kPosePos) = RiT;
    Weight<7>(S, J, jacobians[3]);
  }
  if (jacobians[4] != nullptr) {  // vel_j
    RowJ<3> J = RowJ<3>::Zero();
    J.block<3, 3>(3, 0) = RiT;
    Weight<3>(S, J, jacobians[4]);
  }
  if (jacobians[5] != nullptr) {  // bias_j
    RowJ<6> J = RowJ<6>::Zero();
    J.block<6, 6>(9, 0).setIdentity();
    Weight<6>(S, J, jacobians[5]);
  }
  return true;
}

}  // namespace roamer::estimation
