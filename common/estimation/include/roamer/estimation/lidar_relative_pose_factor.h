#pragma once
// LiDAR relative-pose factor (the paper's e_L, "LiDAR Measurements"; Nubert et al. 2022's
// between factor), also usable as the generic between-pose factor (e.g. T = I at standstill).
//
// Parameter blocks: pose_i[7], pose_j[7] (pose_manifold.h). Measurement T_m = T_{I_i I_j}
// (already in the IMU frame: the LiDAR bridge applies the extrinsics), covariance Σ over the
// [rotation; translation] tangent of T_m.
//   E = T_m⁻¹ · T_i⁻¹ · T_j,   r = Log(E) ∈ R⁶, ordered [rot; trans] (roamer/core/lie.h LogSE3,
//   the exact SE(3) logarithm),   residual = S r with SᵀS = Σ⁻¹ (S = L⁻¹, Σ = LLᵀ).
//
// Jacobians (exact, no small-residual approximation). Let ξ be an SE(3) right perturbation
// T ← T·Exp(ξ), ξ = [φ; ρ]. Then
//   E(T_j Exp ξ_j) = E Exp(ξ_j)                           ⇒ ∂r/∂ξ_j = J_r⁻¹(r)
//   E(T_i Exp ξ_i) = E Exp(−Ad(T_j⁻¹T_i) ξ_i)              ⇒ ∂r/∂ξ_i = −J_r⁻¹(r) Ad(T_j⁻¹T_i)
// with J_r⁻¹ the inverse right Jacobian of SE(3) (RightJacobianInverseSE3 below; Barfoot 2017
// eq. 7.86 for the Q block, Solà et al. 2021 eq. 179). The pose block's tangent is not ξ but
// δ = [δθ (body); δp (world)]: T ⊞ δ = {R Exp δθ, p + δp} = T · {Exp δθ, Rᵀδp}, so to first order
// ξ = M δ with M = blockdiag(I, Rᵀ). The stored Jacobians are ∂r/∂ξ · M (7th column zero).
//
// The paper wraps this factor in a Huber loss; the smoother passes the loss to Ceres.
#include <ceres/sized_cost_function.h>

#include <memory>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::estimation {

/// Inverse right Jacobian of SE(3) for the [rot; trans] ordering:
/// Log(Exp(ξ) Exp(δ)) ≈ ξ + J_r⁻¹(ξ) δ.
Mat6 RightJacobianInverseSE3(const Vec6& xi);

/// ∂ξ/∂δ from the pose block's tangent δ = [δθ; δp] (pose_manifold.h) to the SE(3) right
/// perturbation ξ = [φ; ρ] of T = {R, p}: blockdiag(I, Rᵀ).
Mat6 PoseTangentToSe3(const Mat3& R);

/// Square-root information S = L⁻¹ (Σ = LLᵀ) of an SPD covariance, or why it is not SPD.
Result<Mat6> SqrtInformation6(const Mat6& covariance);

class LidarRelativePoseFactor final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  /// T_prev_curr = T_{I_i I_j}; covariance_rot_trans over its [rot; trans] tangent [rad², m²].
  /// Fails (with the reason) if the covariance is not symmetric positive definite or not finite.
  static Result<std::unique_ptr<LidarRelativePoseFactor>> Create(const Pose3& T_prev_curr,
                                                                 const Mat6& covariance_rot_trans);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const Pose3& measurement() const { return T_meas_; }
  const Mat6& sqrt_information() const { return sqrt_info_; }

 private:
  LidarRelativePoseFactor(const Pose3& T_prev_curr, const Mat6& sqrt_info)
      : T_meas_inv_(T_prev_curr.Inverse()), T_meas_(T_prev_curr), sqrt_info_(sqrt_info) {}
  Pose3 T_meas_inv_;
  Pose3 T_meas_;
  Mat6 sqrt_info_;
};

/// The same residual between any two poses (e.g. "no motion" between two standstill nodes:
/// RelativePoseFactor::Create(Pose3::Identity(), small Σ)).
using RelativePoseFactor = LidarRelativePoseFactor;

}  // namespace roamer::estimation
