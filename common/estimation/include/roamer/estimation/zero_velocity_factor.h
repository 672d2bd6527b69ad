#pragma once
// Zero-velocity (standstill) factor: while the standstill detector (IMU quiet and radar reading
// zero) holds, v_world = 0 with a small σ keeps the estimate from drifting at rest.
//
// Parameter block: vel[3] (v_world). Residual r = v_world / σ (3), Jacobian I/σ.
// No-rotation/no-motion between two standstill nodes: RelativePoseFactor::Create(Pose3::Identity(),
// Σ) from lidar_relative_pose_factor.h (the same residual, T_meas = I).
#include <ceres/sized_cost_function.h>

namespace roamer::estimation {

class ZeroVelocityFactor final : public ceres::SizedCostFunction<3, 3> {
 public:
  /// sigma_mps > 0: standard deviation of each velocity component at rest [m/s].
  explicit ZeroVelocityFactor(double sigma_mps) : inv_sigma_(1.0 / sigma_mps) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int k = 0; k < 3; ++k) residuals[k] = parameters[0][k] * inv_sigma_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int k = 0; k < 9; ++k) jacobians[0][k] = (k % 4 == 0) ? inv_sigma_ : 0.0;
    }
    return true;
  }

 private:
  double inv_sigma_;
};

}  // namespace roamer::estimation
