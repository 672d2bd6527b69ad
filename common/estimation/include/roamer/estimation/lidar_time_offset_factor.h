#pragma once
// LiDAR relative-pose factor with the LiDAR odometry's time offset δt as a parameter block.
//
// Blocks: pose_a[7], vel_a[3], pose_b[7], vel_b[3] of the nodes at the two scan stamps t_a, t_b,
// td[1] (roamer/sim/calibration_error.h convention: a pose stamped t was registered at t − δt).
// Each node's pose is carried back to its scan's true instant, to first order in δt:
//   T_k' = {R_k Exp(−ω_k δt), p_k − v_k δt},   k ∈ {a, b},
// with ω_k the body rate over the scan interval, ω̄ = Log(R_m)/(t_b − t_a) from the measured
// increment itself (a constant: the angular acceleration over δt is second order), v_k the node's
// world velocity. Then the residual of lidar_relative_pose_factor.h on (T_a', T_b'):
//   E = T_m⁻¹ T_a'⁻¹ T_b',  r = Log(E) [rot; trans],  residual = S r.
// Jacobians: with G_a = −J_r⁻¹(r) Ad(T_b'⁻¹ T_a') M(R_a'), G_b = J_r⁻¹(r) M(R_b') the derivatives
// of r w.r.t. the tangent [δθ'; δp'] of T_a', T_b' (PoseTangentToSe3: blockdiag(I, Rᵀ)), and
//   δp' = δp − δt δv − v ε,   δθ' = Exp(ω δt) δθ − ω ε     (ε the perturbation of δt;
//   R Exp(δθ) Exp(−ωδt) = R Exp(−ωδt) Exp(Exp(ωδt) δθ))
// so ∂r/∂δp_k = G_k[:, p], ∂r/∂δθ_k = G_k[:, θ] Exp(ω δt), ∂r/∂v_k = −δt G_k[:, p],
//    ∂r/∂δt = Σ_k (−G_k[:, p] v_k − G_k[:, θ] ω).
// Pose tangent columns: each pose block's Jacobian is 6×7 in the pose_manifold.h [tangent; 0]
// convention with the tangent [δθ (columns 0–2); δp (columns 3–5)].
// At δt = 0 the residual and the pose Jacobians are LidarRelativePoseFactor's.
#include <ceres/sized_cost_function.h>

#include <memory>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::estimation {

class LidarTimeOffsetFactor final : public ceres::SizedCostFunction<6, 7, 3, 7, 3, 1> {
 public:
  /// T_prev_curr over [t_a, t_b] (interval_s > 0), covariance over [rot; trans]; fails if the
  /// covariance is not SPD or an input is not finite.
  static Result<std::unique_ptr<LidarTimeOffsetFactor>> Create(const Pose3& T_prev_curr,
                                                               const Mat6& covariance_rot_trans, double interval_s);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// The body rate used for both ends [rad/s].
  const Vec3& omega_radps() const { return omega_; }

 private:
  LidarTimeOffsetFactor(const Pose3& T_prev_curr, const Mat6& sqrt_info, const Vec3& omega)
      : T_meas_inv_(T_prev_curr.Inverse()), sqrt_info_(sqrt_info), omega_(omega) {}
  Pose3 T_meas_inv_;
  Mat6 sqrt_info_;
  Vec3 omega_;
};

}  // namespace roamer::estimation
