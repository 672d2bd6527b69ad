#pragma once
// Marginalisation of states leaving the fixed-lag window into a linear prior (the Schur
// complement on the linearised system), as sliding-window estimators do (VINS-Fusion's
// MarginalizationInfo/MarginalizationFactor; Leutenegger et al. 2015, OKVIS, Sec. IV-D).
//
// Given the residual blocks r_k(x) that touch a dropped block, linearised at the current x̄:
//   r_k(x̄ ⊞ δ) ≈ r_k + J_k δ      (J_k in tangent coordinates; robust loss applied as Ceres'
//                                    Corrector does: J ← √ρ'(I − α r rᵀ/|r|²) J, r ← √ρ'/(1−α) r)
// stacked into A = [J_m | J_r | r] (dropped m, kept r). In exact arithmetic the prior is the Schur
// complement H* = H_rr − H_rm H_mm⁻¹ H_mr, b* = b_r − H_rm H_mm⁻¹ b_m of H = Σ J_kᵀJ_k, b = Σ J_kᵀr_k.
// It is computed in square-root form instead (as square-root information filters and GTSAM's
// elimination do): a column-pivoted QR of J_m (rank ρ), Qᵀ applied to [J_r | r], the rows below ρ
// compressed by a second QR to [J* | r*] with J* upper triangular, so that ½|J* δ_r + r*|²
// = ½ δᵀH*δ + b*ᵀδ + const. Forming H squares the condition number; the smoother's windows have
// relative-motion information ~1e10 and absolute-position information ~1 (marginalization.cpp).
// No eigenvalue is thresholded in the prior; rank() reports J*'s numerical rank (column-pivoted QR)
// at the MarginalizationOptions thresholds (square-rooted: J*'s singular values are √eig(H*)).
// MarginalizationFactor evaluates r = J* (x ⊟ x̄) + r*, with ⊟ the manifold Minus (pose:
// [Log(q̄⁻¹q); p − p̄]); its Jacobian is J* · ∂(x ⊟ x̄)/∂δ = J* · blockdiag(J_r⁻¹(Log(q̄⁻¹q)), I)
// for a pose, stored with the pose_manifold.h [tangent; 0] convention.
//
// Which manifold: a parameter block of ambient size 7 is a pose (PoseManifold, tangent 6), every
// other block is Euclidean. That is this library's block layout (pose_manifold.h); no other
// 7-sized block exists.
//
// Ownership: AddResidualBlock TAKES OWNERSHIP of the cost function and the loss function (both
// may be deleted when the MarginalizationInfo is destroyed; pass nullptr for no loss). The
// smoother therefore creates them fresh for marginalisation (never a pointer a ceres::Problem
// also owns, never a shared loss instance). The parameter block pointers are only read, during
// Marginalize(); MarginalizationFactor keeps no pointer into the info (it copies J*, r*, x̄), so
// the info may be destroyed right after the factor is built.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "roamer/core/status.h"
#include "roamer/estimation/linearization.h"

namespace roamer::estimation {

struct MarginalizationOptions {
  /// rank(): information (a squared diagonal entry of J*) at or below max(absolute, relative · max)
  /// counts as none. Used for reporting only; the prior keeps every direction.
  double eigenvalue_threshold_absolute = 1e-8;   ///< VINS-Fusion's eps [information units]
  double eigenvalue_threshold_relative = 1e-14;  ///< against the largest (round-off)
};

class MarginalizationInfo {
 public:
  explicit MarginalizationInfo(MarginalizationOptions options = {}) : options_(options) {}
  MarginalizationInfo(const MarginalizationInfo&) = delete;
  MarginalizationInfo& operator=(const MarginalizationInfo&) = delete;

  /// Adds one residual block (takes ownership of cost_function and loss_function). drop_indices
  /// lists which entries of parameter_blocks are marginalised; a block dropped by any residual
  /// is dropped everywhere.
  void AddResidualBlock(ceres::CostFunction* cost_function, ceres::LossFunction* loss_function,
                        std::vector<double*> parameter_blocks, std::vector<int> drop_indices);

  /// Evaluates every added block at the current parameter values, builds and Schur-complements
  /// the system and factorises the prior. Fails (and leaves no prior) on a cost function that
  /// returns false or non-finite values, inconsistent block sizes, bad drop indices, nothing to
  /// drop or nothing kept. Call once.
  Status Marginalize();

  /// After Marginalize(): a random walk of a kept Euclidean block between the marginalisation
  /// and now (a Kalman time update of a parameter the window holds as one constant): the prior's
  /// covariance of that block grows by diag(variance) [block units²], Σ ← Σ + G diag(variance) Gᵀ,
  /// its mean and linearisation point are unchanged. Done in square-root form (no Σ is formed, so
  /// a singular prior is fine); axes with variance 0 are untouched. Fails (prior unchanged) on a
  /// block not in the prior, a pose, a size mismatch or a negative/non-finite variance.
  Status AddRandomWalk(const double* block, const Eigen::VectorXd& variance);

  /// The blocks the prior acts on, in the order MarginalizationFactor expects them.
  std::vector<double*> KeptBlocks() const { return kept_blocks_; }
  bool marginalized() const { return marginalized_; }

  // The prior (valid after a successful Marginalize()).
  const Eigen::MatrixXd& linearized_jacobian() const { return J_lin_; }  ///< J* (n × n)
  const Eigen::VectorXd& linearized_residual() const { return r_lin_; }  ///< r* (n)
  const Eigen::MatrixXd& information() const { return H_; }              ///< H* = J*ᵀJ*
  const Eigen::VectorXd& gradient() const { return b_; }                 ///< b* = J*ᵀr*
  const std::vector<int>& kept_ambient_sizes() const { return kept_ambient_; }
  const std::vector<int>& kept_tangent_sizes() const { return kept_tangent_; }
  /// Values x̄ of the kept blocks when Marginalize() ran.
  const std::vector<std::vector<double>>& linearization_point() const { return x0_; }
  int rank() const { return rank_; }  ///< eigenvalues of H* above the options' thresholds

 private:
  struct Residual {
    std::unique_ptr<ceres::CostFunction> cost;
    std::unique_ptr<ceres::LossFunction> loss;
    std::vector<double*> blocks;
    std::vector<int> drop;
  };
  void UpdateRankAndInformation();  ///< rank_, H_, b_ from J_lin_, r_lin_

  MarginalizationOptions options_;
  std::vector<Residual> residuals_;
  bool marginalized_ = false;
  std::vector<double*> kept_blocks_;
  std::vector<int> kept_ambient_, kept_tangent_;
  std::vector<std::vector<double>> x0_;
  Eigen::MatrixXd J_lin_, H_;
  Eigen::VectorXd r_lin_, b_;
  int rank_ = 0;
};

/// The linear prior left by a marginalisation; parameter blocks = info.KeptBlocks().
class MarginalizationFactor final : public ceres::CostFunction {
 public:
  /// Copies the prior out of a successfully marginalised info.
  explicit MarginalizationFactor(const MarginalizationInfo& info);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::vector<int> ambient_, tangent_, offset_;
  std::vector<std::vector<double>> x0_;
  Eigen::MatrixXd J_lin_;
  Eigen::VectorXd r_lin_;
};

}  // namespace roamer::estimation
