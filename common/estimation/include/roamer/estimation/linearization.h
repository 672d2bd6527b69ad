#pragma once
// The one linearisation of a residual block, shared by the marginalisation (marginalization.h)
// and the smoother's covariance: r_k(x̄ ⊞ δ) ≈ r + J δ at the current parameter values, J in
// tangent coordinates (a pose block's columns are [δθ; δp], pose_manifold.h: the factor's ambient
// Jacobian times PoseManifold::PlusJacobian), the robust loss applied as Ceres' Corrector does
// (ApplyLossCorrection), so that JᵀJ and Jᵀr are the Gauss-Newton information and gradient the
// solver itself uses at x̄.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <vector>

#include "roamer/core/status.h"

namespace roamer::estimation {

/// Ceres' Corrector (internal/ceres/corrector.cc) applied to one residual block's whitened r and
/// J (rows = residuals): makes the robustified cost's Gauss-Newton approximation exact to second
/// order (Triggs et al. 2000, Sec. 4.3).
void ApplyLossCorrection(const ceres::LossFunction& loss, Eigen::Ref<Eigen::VectorXd> r,
                         Eigen::Ref<Eigen::MatrixXd> J);

/// Tangent size of a parameter block of this library (7 → pose, 6; else Euclidean).
int TangentSizeOf(int ambient_size);

struct LinearizedTerm {
  Eigen::VectorXd r;          ///< whitened, loss-corrected residual (m)
  Eigen::MatrixXd J;          ///< [J_1 … J_nb] in tangent coordinates (m × Σ tangent sizes)
  std::vector<int> col;       ///< first column of block i in J
  std::vector<int> tangent;   ///< tangent size of block i
};

/// Evaluates `cost` at `blocks` and linearises it (see the file comment). Fails on an evaluation
/// that returns false or a non-finite residual or Jacobian (reasons: "cost function evaluation
/// failed", "non-finite residual or Jacobian"). The caller checks that blocks match the cost's
/// parameter block sizes.
[[nodiscard]] Status Linearize(const ceres::CostFunction& cost, const ceres::LossFunction* loss,
                               const std::vector<double*>& blocks, LinearizedTerm* out);

}  // namespace roamer::estimation
