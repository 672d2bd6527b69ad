#pragma once
// Velocity and IMU-bias prior (initialisation: v = 0 and b_g from the rest period; restart from
// a saved state): linear, so the Jacobians are constant.
//
// Parameter blocks: vel[3] (v_world), bias[6] ([b_a; b_g]). Residual
//   r = S [v − v₀; b − b₀] (9),   SᵀS = Σ⁻¹ (S = L⁻¹, Σ = LLᵀ),  Σ over [v; b_a; b_g]
// Jacobians: ∂r/∂v = S[:, 0:3], ∂r/∂b = S[:, 3:9].
#include <ceres/sized_cost_function.h>

#include <memory>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::estimation {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9x9 = Eigen::Matrix<double, 9, 9>;

class VelocityBiasPriorFactor final : public ceres::SizedCostFunction<9, 3, 6> {
 public:
  /// covariance over [v (m/s, world); b_a (m/s², IMU); b_g (rad/s, IMU)]; fails if not SPD.
  static Result<std::unique_ptr<VelocityBiasPriorFactor>> Create(const Vec3& v_world_prior_mps,
                                                                 const Vec3& accel_bias_prior_mps2,
                                                                 const Vec3& gyro_bias_prior_radps,
                                                                 const Mat9x9& covariance);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  VelocityBiasPriorFactor(const Vec9& prior, const Mat9x9& sqrt_info)
      : prior_(prior), sqrt_info_(sqrt_info) {}
  Vec9 prior_;
  Mat9x9 sqrt_info_;
};

}  // namespace roamer::estimation
