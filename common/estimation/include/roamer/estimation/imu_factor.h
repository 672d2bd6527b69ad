#pragma once
// IMU factor between two nodes through a preintegration (Forster et al. 2017, eq. 45; the
// paper's e_I, "IMU Measurements").
//
// Parameter blocks: pose_i[7], vel_i[3], bias_i[6], pose_j[7], vel_j[3], bias_j[6]
// (pose layout and tangent: roamer/estimation/pose_manifold.h; bias = [b_a; b_g]).
// Gravity g_w = (0, 0, −g). With δb = b_i − b̄ (b̄: the preintegration's linearisation biases)
// and the first-order corrected deltas ΔR(b_g), Δv(b), Δp(b) (imu_preintegration.h):
//   r_ΔR = Log( ΔR(b_g)ᵀ R_iᵀ R_j )
//   r_Δv = R_iᵀ (v_j − v_i − g_w Δt) − Δv(b)
//   r_Δp = R_iᵀ (p_j − p_i − v_i Δt − ½ g_w Δt²) − Δp(b)
//   r_ba = b_a,j − b_a,i,   r_bg = b_g,j − b_g,i                (bias random walk)
// residual = S · [r_ΔR; r_Δv; r_Δp; r_ba; r_bg], S = ImuPreintegration::sqrt_information()
// (Σ_preint ⊕ σ²_ba Δt I ⊕ σ²_bg Δt I), read at every evaluation so a Repropagate is picked up.
//
// Jacobians w.r.t. the tangent [δθ (body); δp (world)] of each pose (R ← R Exp(δθ),
// p ← p + δp); Jr⁻¹ = J_r⁻¹(r_ΔR), E = Exp(r_ΔR), Jb = J_r(∂ΔR/∂b_g δb_g):
//   r_ΔR: ∂/∂θ_i = −Jr⁻¹ R_jᵀ R_i,  ∂/∂θ_j = Jr⁻¹,  ∂/∂b_g,i = −Jr⁻¹ Eᵀ Jb ∂ΔR/∂b_g
//         (Forster App. C, "Jacobians of residual errors")
//   r_Δv: ∂/∂θ_i = (R_iᵀ (v_j − v_i − g_w Δt))^,  ∂/∂v_i = −R_iᵀ,  ∂/∂v_j = R_iᵀ,
//         ∂/∂b_a,i = −∂Δv/∂b_a,  ∂/∂b_g,i = −∂Δv/∂b_g
//   r_Δp: ∂/∂θ_i = (R_iᵀ (p_j − p_i − v_i Δt − ½ g_w Δt²))^,  ∂/∂p_i = −R_iᵀ,  ∂/∂p_j = R_iᵀ,
//         ∂/∂v_i = −R_iᵀ Δt,  ∂/∂b_a,i = −∂Δp/∂b_a,  ∂/∂b_g,i = −∂Δp/∂b_g
//   r_b:  ∂/∂b_i = −I6, ∂/∂b_j = I6
// (Forster perturbs p ← p + R δp; our world-frame δp is why ∂r_Δp/∂p is R_iᵀ instead of I.)
// Pose Jacobians are stored in the first 6 of 7 ambient columns, the 7th zero (PoseManifold).
//
// Bias drift: the first-order correction is valid while |b_i − b̄| is small. The smoother checks
// ImuPreintegration::ShouldRepropagate before each solve and calls Repropagate(b_i) when it is
// true (thresholds in the smoother's params); the factor needs no rebuild, it reads the
// preintegration through its pointer.
#include <ceres/sized_cost_function.h>

#include "roamer/estimation/imu_preintegration.h"

namespace roamer::estimation {

class ImuFactor final : public ceres::SizedCostFunction<15, 7, 3, 6, 7, 3, 6> {
 public:
  /// `preintegration` is owned by the caller and must outlive the factor (and not be modified
  /// while Ceres evaluates). gravity_mps2: magnitude g of g_w = (0, 0, −g) [m/s²].
  ImuFactor(const ImuPreintegration* preintegration, double gravity_mps2)
      : pre_(preintegration), gravity_mps2_(gravity_mps2) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const ImuPreintegration* preintegration() const { return pre_; }

 private:
  const ImuPreintegration* pre_;
  double gravity_mps2_;
};

}  // namespace roamer::estimation
