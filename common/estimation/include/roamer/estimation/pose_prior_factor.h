#pragma once
// Pose prior (initialisation, restart from a saved state): the pose block near T_prior.
//
// Parameter block: pose[7] (pose_manifold.h). Residual, in the manifold's own tangent ordering
// [δθ (body); δp (world)] so that Σ is the covariance Ceres reports for the block:
//   r = S [Log(R₀ᵀ R); p − p₀],   SᵀS = Σ⁻¹ (S = L⁻¹, Σ = LLᵀ)
// Jacobian w.r.t. [δθ; δp]: S · blockdiag(J_r⁻¹(Log(R₀ᵀR)), I) (R Exp δθ ⇒ Log(R₀ᵀR Exp δθ) ≈
// φ + J_r⁻¹(φ) δθ, Forster eq. 8), stored in the first 6 of 7 columns.
#include <ceres/sized_cost_function.h>

#include <memory>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::estimation {

class PosePriorFactor final : public ceres::SizedCostFunction<6, 7> {
 public:
  /// covariance_rot_pos over [δθ (rad, body); δp (m, world)]; fails if not SPD or not finite.
  static Result<std::unique_ptr<PosePriorFactor>> Create(const Pose3& T_world_imu_prior,
                                                         const Mat6& covariance_rot_pos);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  PosePriorFactor(const Pose3& prior, const Mat6& sqrt_info)
      : prior_(prior), sqrt_info_(sqrt_info) {}
  Pose3 prior_;
  Mat6 sqrt_info_;
};

/// Gauge anchor: holds the 4 unobservable directions of a LiDAR/radar-inertial window — position
/// and yaw about world z (gravity fixes roll and pitch) — of one node at given values. It is a
/// choice of gauge, not information: the smoother puts it on the window's oldest node and never
/// marginalises it; the window's priors carry no gauge information (TiltPriorFactor).
/// Parameter block: pose[7]. Residual
///   r = [ (p − p_a) / σ_p ;  e_zᵀ Log(R R_aᵀ) / σ_ψ ]
/// Jacobian w.r.t. [δθ; δp] (R Exp δθ R_aᵀ = Exp(R δθ) R R_aᵀ, so with φ = Log(R R_aᵀ)
/// Log(·) ≈ φ + J_l⁻¹(φ) R δθ): [ 0, I/σ_p ; e_zᵀ J_l⁻¹(φ) R / σ_ψ, 0 ], in the first 6 of 7 columns.
class GaugeAnchorFactor final : public ceres::SizedCostFunction<4, 7> {
 public:
  GaugeAnchorFactor(const Pose3& T_world_imu_anchor, double sigma_position_m, double sigma_yaw_rad)
      : anchor_{NormalizeRotation(T_world_imu_anchor.R), T_world_imu_anchor.p},
        inv_sigma_p_(1.0 / sigma_position_m),
        inv_sigma_yaw_(1.0 / sigma_yaw_rad) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Pose3 anchor_;
  double inv_sigma_p_, inv_sigma_yaw_;
};

/// Tilt prior: roll and pitch only, as the horizontal components of the world-frame rotation
/// error, so that it carries no information on the gauge (position, yaw about world z).
/// Parameter block: pose[7]. With φ = Log(R R₀ᵀ) and P = [e_x e_y]ᵀ:
///   r = S P φ,  SᵀS = Σ⁻¹ (Σ: 2×2 covariance of the world-frame tilt [rad²]),
///   ∂r/∂δθ = S P J_l⁻¹(φ) R, ∂r/∂δp = 0 (stored in the first 6 of 7 columns).
class TiltPriorFactor final : public ceres::SizedCostFunction<2, 7> {
 public:
  /// Fails if the covariance is not symmetric positive definite or anything is not finite.
  static Result<std::unique_ptr<TiltPriorFactor>> Create(const Mat3& R_world_imu_prior,
                                                         const Eigen::Matrix2d& covariance_world_xy);
  /// The world-frame tilt covariance of a body-frame rotation covariance: (R Σ_b Rᵀ)_xy.
  static Eigen::Matrix2d WorldTiltCovariance(const Mat3& R_world_imu, const Mat3& cov_rot_body);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  TiltPriorFactor(const Mat3& R0, const Eigen::Matrix2d& S) : R0_(R0), S_(S) {}
  Mat3 R0_;
  Eigen::Matrix2d S_;
};

}  // namespace roamer::estimation
