#pragma once
// The pose parameter block and its manifold, shared by every factor and by the smoother.
//
// Block layout (binding for all estimation code): double[7] = [px, py, pz, qx, qy, qz, qw], the
// pose T_world_imu with the quaternion in Eigen's coefficient order (x, y, z, w).
//
// Tangent (6) = [δθ (3, body frame, rad); δp (3, world frame, m)]: rotation first, as everywhere in
// this code base (lie.h's SE(3) tangent, the IMU preintegration's [rot, vel, pos], the LiDAR
// measurement covariance, factor Jacobians, marginalisation, the window's covariance,
// InitialState, EstimatorState::pose_covariance_rot_pos and the State message). Covariances move
// between them without reordering; the one conversion to another convention is to ROS's
// [x y z rx ry rz] (roamer/core/ros_conventions.h).
//   Plus:  q ← q ⊗ Exp(δθ),  p ← p + δp            (right perturbation, Forster et al. 2017 eq. 5)
//   Minus: y ⊟ x = [Log(q_x⁻¹ ⊗ q_y); p_y − p_x]
//
// The "[I; 0] trick" (as in VINS-Fusion's PoseLocalParameterization):
// every factor of this library computes its Jacobian analytically w.r.t. the TANGENT vector
// [δθ; δp] and stores it in the first 6 of the 7 ambient columns (columns kPoseRot.. rotation,
// kPosePos.. position), with the 7th column zero.
// PlusJacobian therefore returns [I6; 0] (7×6) rather than the true ∂Plus/∂δ, so that the
// product Ceres forms, J_ambient · PlusJacobian, is exactly the tangent Jacobian the factor
// wrote. Consequences:
//   * Only cost functions that follow this convention may be attached to a pose block (a cost
//     function with true ambient Jacobians, e.g. an AutoDiffCostFunction on the quaternion, would
//     be silently wrong). All factors in roamer/estimation follow it.
//   * MinusJacobian returns the matching [I6 0] (6×7), so MinusJacobian · PlusJacobian = I6.
//   * ceres::GradientChecker cannot be applied to such a cost function directly (its numeric side
//     differentiates the ambient parameters and multiplies by PlusJacobian). The tests instead
//     differentiate the residual through the real Plus (tests/estimation/jacobian_check.h).
#include <ceres/manifold.h>

#include "roamer/core/lie.h"

namespace roamer::estimation {

constexpr int kPoseAmbientSize = 7;
constexpr int kPoseTangentSize = 6;
/// First tangent index (and Jacobian column) of δθ and of δp.
constexpr int kPoseRot = 0;
constexpr int kPosePos = 3;

class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseAmbientSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  /// [I6; 0], row-major 7×6 (see the file comment: not the true ∂Plus/∂δ, on purpose).
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  /// [I6 0], row-major 6×7.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

/// Reads a pose block into a Pose3 (the quaternion is normalised).
Pose3 PoseFromBlock(const double* x);
/// Writes a Pose3 into a pose block.
void PoseToBlock(const Pose3& T_world_imu, double* x);
/// y ⊟ x on pose blocks (the PoseManifold's Minus), as an Eigen vector [δθ; δp].
Vec6 PoseMinus(const double* y, const double* x);

}  // namespace roamer::estimation
