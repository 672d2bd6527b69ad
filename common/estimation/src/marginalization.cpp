#include "roamer/estimation/marginalization.h"

#include "roamer/estimation/linearization.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "roamer/core/lie.h"
#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

namespace {
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A = [J_e | J_k | r] (n_elim, n_keep, 1 columns) → [J* | r*] with ½|J* δ_k + r*|² = the minimum
/// over δ_e of ½|J_e δ_e + J_k δ_k + r|² (+ a constant):
///  1. column-pivoted QR of the eliminated columns: Q₁ᵀ J_e = [R_ee; 0] with rank ρ;
///  2. the rows of Q₁ᵀ [J_k | r] below ρ are what δ_e cannot absorb;
///  3. a second QR compresses them to n_keep rows (J* upper triangular).
void EliminateLeading(const Eigen::MatrixXd& A, int n_elim, int n_keep, Eigen::MatrixXd* J,
                      Eigen::VectorXd* r) {
  const Eigen::MatrixXd elim = A.leftCols(n_elim);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_m(elim);
  const Eigen::MatrixXd rest = qr_m.householderQ().transpose() * A.rightCols(n_keep + 1);
  const int rho = static_cast<int>(qr_m.rank());
  const Eigen::MatrixXd marg_rows = rest.bottomRows(rest.rows() - rho);
  Eigen::MatrixXd Rk = Eigen::MatrixXd::Zero(std::max<Eigen::Index>(marg_rows.rows(), n_keep + 1), n_keep + 1);
  Rk.topRows(marg_rows.rows()) = marg_rows;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr_k(Rk);
  const Eigen::MatrixXd R = qr_k.matrixQR().topRows(n_keep + 1).triangularView<Eigen::Upper>();
  *J = R.topLeftCorner(n_keep, n_keep);
  *r = R.topRightCorner(n_keep, 1);
}
}  // namespace

void MarginalizationInfo::AddResidualBlock(ceres::CostFunction* cost_function,
                                           ceres::LossFunction* loss_function,
                                           std::vector<double*> parameter_blocks,
                                           std::vector<int> drop_indices) {
  residuals_.push_back({std::unique_ptr<ceres::CostFunction>(cost_function),
                        std::unique_ptr<ceres::LossFunction>(loss_function),
                        std::move(parameter_blocks), std::move(drop_indices)});
}

Status MarginalizationInfo::Marginalize() {
  if (marginalized_) return Status::Error("Marginalize() already ran");
  if (residuals_.empty()) return Status::Error("no residual blocks to marginalise");

  // Blocks, their sizes, dropped or kept, in first-appearance order.
  struct BlockInfo {
    int ambient = 0;
    bool dropped = false;
    int offset = -1;  // tangent offset in H
  };
  std::unordered_map<double*, BlockInfo> info;
  std::vector<double*> order;
  for (size_t k = 0; k < residuals_.size(); ++k) {
    const Residual& res = residuals_[k];
    if (!res.cost) return Status::Error("residual " + std::to_string(k) + " has no cost function");
    const std::vector<int32_t>& sizes = res.cost->parameter_block_sizes();
    if (sizes.size() != res.blocks.size()) {
      return Status::Error("residual " + std::to_string(k) + ": " +
                           std::to_string(res.blocks.size()) + " blocks given, cost function has " +
                           std::to_string(sizes.size()));
    }
    for (size_t i = 0; i < res.blocks.size(); ++i) {
      if (res.blocks[i] == nullptr) {
        return Status::Error("residual " + std::to_string(k) + ": null parameter block");
      }
      auto [it, inserted] = info.try_emplace(res.blocks[i]);
      if (inserted) {
        it->second.ambient = sizes[i];
        order.push_back(res.blocks[i]);
      } else if (it->second.ambient != sizes[i]) {
        return Status::Error(
            "residual " + std::to_string(k) + ": parameter block used with sizes " +
            std::to_string(it->second.ambient) + " and " + std::to_string(sizes[i]));
      }
    }
    for (int d : res.drop) {
      if (d < 0 || d >= static_cast<int>(res.blocks.size())) {
        return Status::Error("residual " + std::to_string(k) + ": drop index " + std::to_string(d) +
                             " out of range");
      }
      info[res.blocks[d]].dropped = true;
    }
  }
  int n_kept = 0, n_drop = 0;
  std::vector<double*> kept;
  for (double* b : order) {
    if (!info[b].dropped) {
      info[b].offset = n_kept;
      n_kept += TangentSizeOf(info[b].ambient);
      kept.push_back(b);
    }
  }
  for (double* b : order) {
    if (info[b].dropped) {
      info[b].offset = n_kept + n_drop;
      n_drop += TangentSizeOf(info[b].ambient);
    }
  }
  if (n_drop == 0) return Status::Error("no parameter block is marked for dropping");
  if (n_kept == 0) return Status::Error("every parameter block is dropped: nothing keeps a prior");

  // Linearise every block row (whitened, loss-corrected) into one stacked system
  // A = [J_dropped | J_kept | r], tangent coordinates.
  const int n = n_kept + n_drop;
  int total_rows = 0;
  for (const Residual& res : residuals_) total_rows += res.cost->num_residuals();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(std::max(total_rows, n + 1), n + 1);
  int row = 0;
  for (size_t k = 0; k < residuals_.size(); ++k) {
    const Residual& res = residuals_[k];
    const int m = res.cost->num_residuals();
    const size_t nb = res.blocks.size();
    LinearizedTerm lin;
    if (const Status st = Linearize(*res.cost, res.loss.get(), res.blocks, &lin); !st) {
      return Status::Error("residual " + std::to_string(k) + ": " + st.reason);
    }
    const Eigen::MatrixXd& J = lin.J;
    const Eigen::VectorXd& r = lin.r;
    // Scatter into A: dropped blocks first (columns 0..n_drop), then kept, then r.
    int c = 0;
    for (size_t i = 0; i < nb; ++i) {
      const BlockInfo& bi = info[res.blocks[i]];
      const int ti = TangentSizeOf(bi.ambient);
      const int col = bi.dropped ? bi.offset - n_kept : n_drop + bi.offset;
      A.block(row, col, m, ti) += J.middleCols(c, ti);
      c += ti;
    }
    A.block(row, n, m, 1) = r;
    row += m;
  }

  // Square-root elimination (QR), not the Schur complement of H = AᵀA: forming H squares the
  // condition number, and this window's is large (MTi-class IMU chains give ~1e10 information on
  // relative motion, the absolute position ~1). QR works on A and loses only ε·cond(A). (Measured
  // on default_s1, both forms give the same estimate to the printed digits; QR is kept for its
  // margin, not for a difference observed.)
  EliminateLeading(A, n_drop, n_kept, &J_lin_, &r_lin_);
  if (!J_lin_.allFinite() || !r_lin_.allFinite()) {
    return Status::Error("marginalisation produced a non-finite prior");
  }
  UpdateRankAndInformation();

  kept_blocks_ = kept;
  kept_ambient_.clear();
  kept_tangent_.clear();
  x0_.clear();
  for (double* b : kept) {
    const int amb = info[b].ambient;
    kept_ambient_.push_back(amb);
    kept_tangent_.push_back(TangentSizeOf(amb));
    x0_.emplace_back(b, b + amb);
  }
  marginalized_ = true;
  return Status::Ok();
}

void MarginalizationInfo::UpdateRankAndInformation() {
  // Rank for reporting: a column-pivoted QR of J* with the options' thresholds (square-rooted,
  // since J*'s singular values are the square roots of H*'s eigenvalues).
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_rank(J_lin_);
  const double smax = qr_rank.maxPivot();
  const double thr = std::max(std::sqrt(options_.eigenvalue_threshold_absolute),
                              std::sqrt(options_.eigenvalue_threshold_relative) * smax);
  qr_rank.setThreshold(smax > 0.0 ? thr / smax : 0.0);
  rank_ = static_cast<int>(qr_rank.rank());
  H_ = J_lin_.transpose() * J_lin_;
  b_ = J_lin_.transpose() * r_lin_;
}

Status MarginalizationInfo::AddRandomWalk(const double* block, const Eigen::VectorXd& variance) {
  if (!marginalized_) return Status::Error("AddRandomWalk() before Marginalize()");
  const auto it = std::find(kept_blocks_.begin(), kept_blocks_.end(), block);
  if (it == kept_blocks_.end()) return Status::Error("AddRandomWalk(): the block is not in the prior");
  const size_t k = static_cast<size_t>(it - kept_blocks_.begin());
  if (kept_ambient_[k] == kPoseAmbientSize) return Status::Error("AddRandomWalk(): a pose block");
  if (variance.size() != kept_tangent_[k]) {
    return Status::Error("AddRandomWalk(): variance size differs from the block's");
  }
  int offset = 0;
  for (size_t i = 0; i < k; ++i) offset += kept_tangent_[i];
  std::vector<int> axes;
  for (int i = 0; i < variance.size(); ++i) {
    if (!std::isfinite(variance[i]) || variance[i] < 0.0) {
      return Status::Error("AddRandomWalk(): a variance is negative or not finite");
    }
    if (variance[i] > 0.0) axes.push_back(i);
  }
  if (axes.empty()) return Status::Ok();
  // The prior is on the value c₀ at marginalisation; the window's block is c₁ = c₀ + w,
  // w ~ N(0, diag(variance)). Stack ½|J*_c δc₀ + J*_rest δ_rest + r*|² + ½|W (δc₁ − δc₀)|²
  // (W = diag(variance)^(−1/2); both δ about the same x̄, so the walk's residual has zero mean)
  // and eliminate δc₀: what is left is the prior on [δ_rest, δc₁], covariance Σ + G Q Gᵀ.
  const int n = static_cast<int>(J_lin_.cols());
  const int m = static_cast<int>(axes.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + m, m + n + 1);
  A.block(0, m, n, n) = J_lin_;
  A.block(0, m + n, n, 1) = r_lin_;
  for (int j = 0; j < m; ++j) {
    const int col = offset + axes[j];
    A.block(0, j, n, 1) = J_lin_.col(col);
    A.block(0, m + col, n, 1).setZero();
    const double w = 1.0 / std::sqrt(variance[axes[j]]);
    A(n + j, j) = -w;
    A(n + j, m + col) = w;
  }
  Eigen::MatrixXd J;
  Eigen::VectorXd r;
  EliminateLeading(A, m, n, &J, &r);
  if (!J.allFinite() || !r.allFinite()) return Status::Error("AddRandomWalk(): non-finite prior");
  J_lin_ = std::move(J);
  r_lin_ = std::move(r);
  UpdateRankAndInformation();
  return Status::Ok();
}

MarginalizationFactor::MarginalizationFactor(const MarginalizationInfo& info)
    : ambient_(info.kept_ambient_sizes()),
      tangent_(info.kept_tangent_sizes()),
      x0_(info.linearization_point()),
      J_lin_(info.linearized_jacobian()),
      r_lin_(info.linearized_residual()) {
  int offset = 0;
  for (size_t k = 0; k < ambient_.size(); ++k) {
    mutable_parameter_block_sizes()->push_back(ambient_[k]);
    offset_.push_back(offset);
    offset += tangent_[k];
  }
  set_num_residuals(offset);
}

bool MarginalizationFactor::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const int n = num_residuals();
  Eigen::VectorXd dx(n);
  std::vector<Mat3> Jr_inv(ambient_.size());
  for (size_t k = 0; k < ambient_.size(); ++k) {
    if (ambient_[k] == kPoseAmbientSize) {
      const Vec6 d = PoseMinus(parameters[k], x0_[k].data());
      dx.segment<6>(offset_[k]) = d;
      Jr_inv[k] = RightJacobianInverseSO3(d.segment<3>(kPoseRot));
    } else {
      for (int i = 0; i < ambient_[k]; ++i) dx[offset_[k] + i] = parameters[k][i] - x0_[k][i];
    }
  }
  Eigen::Map<Eigen::VectorXd>{residuals, n} = J_lin_ * dx + r_lin_;
  if (jacobians == nullptr) return true;
  for (size_t k = 0; k < ambient_.size(); ++k) {
    if (jacobians[k] == nullptr) continue;
    Eigen::Map<RowMat> J(jacobians[k], n, ambient_[k]);
    J.setZero();
    if (ambient_[k] == kPoseAmbientSize) {
      J.middleCols<3>(kPoseRot) = J_lin_.middleCols<3>(offset_[k] + kPoseRot) * Jr_inv[k];
      J.middleCols<3>(kPosePos) = J_lin_.middleCols<3>(offset_[k] + kPosePos);
    } else {
      J = J_lin_.middleCols(offset_[k], ambient_[k]);
    }
  }
  return true;
}

}  // namespace roamer::estimation
