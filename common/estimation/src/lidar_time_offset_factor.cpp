#include "roamer/estimation/lidar_time_offset_factor.h"

#include <cmath>

#include "roamer/estimation/lidar_relative_pose_factor.h"
#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

namespace {
using RowMat67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;
using RowMat63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;

bool Finite(const LidarEndCarry& c) {
  return std::isfinite(c.td_lin_s) && c.R_shift.allFinite() && c.v_body_mps.allFinite() && c.p_body_m.allFinite() &&
         c.v_world_mps.allFinite() && c.p_world_m.allFinite() && c.gyro_radps.allFinite();
}

// One end carried to t_k − δt, with what its Jacobians need (header: T_k', v_τ, and the maps of
// the node's δθ to δθ' and δp').
struct CarriedEnd {
  Pose3 T;
  Vec3 v_tau;
  Mat3 rot_of_rot;  ///< ∂δθ'/∂δθ = Exp(ω ε) Aᵀ
  Mat3 pos_of_rot;  ///< ∂δp'/∂δθ = −R [b_p − ε b_v]×
};

CarriedEnd Carry(const LidarEndCarry& c, const Pose3& T_node, const Vec3& v_node, double td_s) {
  const double eps = td_s - c.td_lin_s;
  const Mat3 R_tau = T_node.R * c.R_shift;
  const Vec3 w_body = c.p_body_m - eps * c.v_body_mps;
  CarriedEnd e;
  e.T.R = R_tau * ExpSO3(-c.gyro_radps * eps);
  e.T.p = T_node.p - td_s * v_node + (c.p_world_m - eps * c.v_world_mps) + T_node.R * w_body;
  e.v_tau = v_node + c.v_world_mps + T_node.R * c.v_body_mps;
  e.rot_of_rot = ExpSO3(c.gyro_radps * eps) * c.R_shift.transpose();
  e.pos_of_rot = -T_node.R * Skew(w_body);
  return e;
}

}  // namespace

LidarEndCarry LidarEndCarry::FirstOrder(const Vec3& gyro_radps) {
  LidarEndCarry c;
  c.gyro_radps = gyro_radps;
  return c;
}

LidarEndCarry LidarEndCarry::FromImu(double td_lin_s, const Mat3& dR, const Vec3& dv_mps, const Vec3& dp_m,
                                     const Vec3& gyro_radps, double gravity_mps2) {
  // Forster eq. 33–35 over [t_i, t_j]: R_j = R_i ΔR, v_j = v_i + g Δt + R_i Δv,
  // p_j = p_i + v_i Δt + ½ g Δt² + R_i Δp. For s > 0 the node is the later state j (τ = i, Δt = s),
  // solved for i: R_τ = R ΔRᵀ, v_τ = v − g s − R ΔRᵀ Δv, p_τ = p − s v + ½ g s² + R ΔRᵀ (s Δv − Δp).
  // For s < 0 the node is i and τ = j (Δt = −s). Both give c_v = −g s, c_p = ½ g s².
  const Vec3 g_w(0.0, 0.0, -gravity_mps2);
  LidarEndCarry c;
  c.td_lin_s = td_lin_s;
  c.gyro_radps = gyro_radps;
  c.v_world_mps = -g_w * td_lin_s;
  c.p_world_m = 0.5 * g_w * td_lin_s * td_lin_s;
  if (td_lin_s >= 0.0) {
    c.R_shift = dR.transpose();
    c.v_body_mps = -dR.transpose() * dv_mps;
    c.p_body_m = dR.transpose() * (td_lin_s * dv_mps - dp_m);
  } else {
    c.R_shift = dR;
    c.v_body_mps = dv_mps;
    c.p_body_m = dp_m;
  }
  return c;
}

Result<std::unique_ptr<LidarTimeOffsetFactor>> LidarTimeOffsetFactor::Create(const Pose3& T_prev_curr,
                                                                             const Mat6& covariance_rot_trans,
                                                                             const LidarEndCarry& carry_a,
                                                                             const LidarEndCarry& carry_b) {
  using R = Result<std::unique_ptr<LidarTimeOffsetFactor>>;
  if (!T_prev_curr.R.allFinite() || !T_prev_curr.p.allFinite())
    return R::Error("LiDAR relative pose has non-finite entries");
  if (!Finite(carry_a) || !Finite(carry_b)) return R::Error("LiDAR time-offset carry has non-finite entries");
  Result<Mat6> S = SqrtInformation6(covariance_rot_trans);
  if (!S) return R::Error("LiDAR relative pose: " + S.reason);
  const Mat3 Rm = NormalizeRotation(T_prev_curr.R);
  LidarEndCarry a = carry_a, b = carry_b;
  a.R_shift = NormalizeRotation(a.R_shift);
  b.R_shift = NormalizeRotation(b.R_shift);
  return R::Ok(std::unique_ptr<LidarTimeOffsetFactor>(new LidarTimeOffsetFactor({Rm, T_prev_curr.p}, *S, a, b)));
}

Result<std::unique_ptr<LidarTimeOffsetFactor>> LidarTimeOffsetFactor::CreateFirstOrder(
    const Pose3& T_prev_curr, const Mat6& covariance_rot_trans, double interval_s) {
  using R = Result<std::unique_ptr<LidarTimeOffsetFactor>>;
  if (!T_prev_curr.R.allFinite()) return R::Error("LiDAR relative pose has non-finite entries");
  if (!(interval_s > 0.0) || !std::isfinite(interval_s)) return R::Error("LiDAR interval must be > 0");
  const LidarEndCarry c = LidarEndCarry::FirstOrder(LogSO3(NormalizeRotation(T_prev_curr.R)) / interval_s);
  return Create(T_prev_curr, covariance_rot_trans, c, c);
}

bool LidarTimeOffsetFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Vec3> va(parameters[1]);
  const Eigen::Map<const Vec3> vb(parameters[3]);
  const double td = parameters[4][0];
  const CarriedEnd a = Carry(carry_[0], PoseFromBlock(parameters[0]), va, td);
  const CarriedEnd b = Carry(carry_[1], PoseFromBlock(parameters[2]), vb, td);
  const Pose3 E = T_meas_inv_ * a.T.Inverse() * b.T;
  const Vec6 r = LogSE3(E);
  Eigen::Map<Vec6>{residuals} = sqrt_info_ * r;
  if (jacobians == nullptr) return true;
  const Mat6 Jr_inv = RightJacobianInverseSE3(r);
  const Mat6 Ga = -sqrt_info_ * Jr_inv * AdjointSE3(b.T.Inverse() * a.T) * PoseTangentToSe3(a.T.R);
  const Mat6 Gb = sqrt_info_ * Jr_inv * PoseTangentToSe3(b.T.R);
  auto pose_jacobian = [](const Mat6& G, const CarriedEnd& e, double* out) {
    RowMat67 J = RowMat67::Zero();
    J.middleCols<3>(kPosePos) = G.middleCols<3>(kPosePos);
    J.middleCols<3>(kPoseRot) = G.middleCols<3>(kPoseRot) * e.rot_of_rot + G.middleCols<3>(kPosePos) * e.pos_of_rot;
    Eigen::Map<RowMat67>{out} = J;
  };
  if (jacobians[0] != nullptr) pose_jacobian(Ga, a, jacobians[0]);
  if (jacobians[1] != nullptr) Eigen::Map<RowMat63>{jacobians[1]} = -td * Ga.middleCols<3>(kPosePos);
  if (jacobians[2] != nullptr) pose_jacobian(Gb, b, jacobians[2]);
  if (jacobians[3] != nullptr) Eigen::Map<RowMat63>{jacobians[3]} = -td * Gb.middleCols<3>(kPosePos);
  if (jacobians[4] != nullptr) {
    Eigen::Map<Vec6>{jacobians[4]} =
        -Ga.middleCols<3>(kPoseRot) * carry_[0].gyro_radps - Ga.middleCols<3>(kPosePos) * a.v_tau -
        Gb.middleCols<3>(kPoseRot) * carry_[1].gyro_radps - Gb.middleCols<3>(kPosePos) * b.v_tau;
  }
  return true;
}

}  // namespace roamer::estimation
