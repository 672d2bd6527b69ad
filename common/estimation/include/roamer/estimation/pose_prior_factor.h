#pragma once
// Pose prior (initialisation, restart from a saved state): the pose block near T_prior.
//
// Parameter block: pose[7] (pose_manifold.h). Residual, in the manifold's own tangent ordering
// [δp (world); δθ (body)] so that Σ is the covariance Ceres reports for the block:
//   r = S [p − p₀; Log(R₀ᵀ R)],   SᵀS = Σ⁻¹ (S = L⁻¹, Σ = LLᵀ)
// Jacobian w.r.t. [δp; δθ]: S · blockdiag(I, J_r⁻¹(Log(R₀ᵀR))) (R Exp δθ ⇒ Log(R₀ᵀR Exp δθ) ≈
// φ + J_r⁻¹(φ) δθ, Forster eq. 8), stored in the first 6 of 7 columns.
#include <ceres/sized_cost_function.h>

#include <memory>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::estimation {

class PosePriorFactor final : public ceres::SizedCostFunction<6, 7> {
 public:
  /// covariance_p_theta over [δp (m, world); δθ (rad, body)]; fails if not SPD or not finite.
  static Result<std::unique_ptr<PosePriorFactor>> Create(const Pose3& T_world_imu_prior,
                                                         const Mat6& covariance_p_theta);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  PosePriorFactor(const Pose3& prior, const Mat6& sqrt_info)
      : prior_(prior), sqrt_info_(sqrt_info) {}
  Pose3 prior_;
  Mat6 sqrt_info_;
};

}  // namespace roamer::estimation
