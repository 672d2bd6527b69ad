#pragma once
// Analytic vs numeric Jacobians through the manifold, with ceres::GradientChecker.
//
// Our pose factors store TANGENT Jacobians in the ambient columns (PoseManifold's [I; 0] trick),
// so GradientChecker cannot probe them directly: its numeric side differentiates the 7 ambient
// pose parameters. TangentCostFunction re-parameterises a cost function by tangent increments
// δ around a point x0 through the REAL PoseManifold::Plus, x = x0 ⊞ δ; its analytic Jacobian at
// δ = 0 is the wrapped J_ambient · PlusJacobian (what Ceres' solver uses), and GradientChecker's
// numeric derivative of r(x0 ⊞ δ) w.r.t. δ is the true tangent Jacobian. Any error in a factor's
// Jacobian (or in the manifold convention) makes the probe fail.
#include <ceres/cost_function.h>
#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace roamer::estimation::testing {

class TangentCostFunction final : public ceres::CostFunction {
 public:
  /// manifolds[k] may be nullptr (Euclidean). Nothing is owned.
  TangentCostFunction(const ceres::CostFunction* f, std::vector<const ceres::Manifold*> manifolds,
                      std::vector<std::vector<double>> x0)
      : f_(f), manifolds_(std::move(manifolds)), x0_(std::move(x0)) {
    set_num_residuals(f->num_residuals());
    for (size_t k = 0; k < x0_.size(); ++k) {
      mutable_parameter_block_sizes()->push_back(manifolds_[k] ? manifolds_[k]->TangentSize()
                                                               : f->parameter_block_sizes()[k]);
    }
  }

  bool Evaluate(double const* const* delta, double* residuals, double** jacobians) const override {
    const size_t n = x0_.size();
    std::vector<std::vector<double>> x(n);
    std::vector<const double*> xp(n);
    for (size_t k = 0; k < n; ++k) {
      x[k] = x0_[k];
      if (manifolds_[k]) {
        manifolds_[k]->Plus(x0_[k].data(), delta[k], x[k].data());
      } else {
        for (size_t i = 0; i < x[k].size(); ++i) x[k][i] += delta[k][i];
      }
      xp[k] = x[k].data();
    }
    if (jacobians == nullptr) return f_->Evaluate(xp.data(), residuals, nullptr);
    using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const int m = num_residuals();
    std::vector<RowMat> J_amb(n);
    std::vector<double*> jp(n, nullptr);
    for (size_t k = 0; k < n; ++k) {
      if (jacobians[k] == nullptr) continue;
      J_amb[k].resize(m, static_cast<int>(x0_[k].size()));
      jp[k] = J_amb[k].data();
    }
    if (!f_->Evaluate(xp.data(), residuals, jp.data())) return false;
    for (size_t k = 0; k < n; ++k) {
      if (jacobians[k] == nullptr) continue;
      const int amb = static_cast<int>(x0_[k].size());
      Eigen::Map<RowMat> out(jacobians[k], m, parameter_block_sizes()[k]);
      if (manifolds_[k]) {
        RowMat P(amb, manifolds_[k]->TangentSize());
        manifolds_[k]->PlusJacobian(x[k].data(), P.data());
        out = J_amb[k] * P;
      } else {
        out = J_amb[k];
      }
    }
    return true;
  }

 private:
  const ceres::CostFunction* f_;
  std::vector<const ceres::Manifold*> manifolds_;
  std::vector<std::vector<double>> x0_;
};

/// Probes f at x0 (one vector per block). Returns true if all Jacobians agree within
/// relative_precision; *log gets GradientChecker's report on failure.
inline bool CheckJacobians(const ceres::CostFunction& f,
                           const std::vector<const ceres::Manifold*>& manifolds,
                           const std::vector<std::vector<double>>& x0, double relative_precision,
                           std::string* log = nullptr, double* max_relative_error = nullptr) {
  TangentCostFunction tangent(&f, manifolds, x0);
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = 1e-3;
  ceres::GradientChecker checker(
      &tangent, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), options);
  std::vector<std::vector<double>> zeros;
  std::vector<const double*> zp;
  for (int size : tangent.parameter_block_sizes()) zeros.emplace_back(size, 0.0);
  for (const auto& z : zeros) zp.push_back(z.data());
  ceres::GradientChecker::ProbeResults results;
  const bool ok = checker.Probe(zp.data(), relative_precision, &results);
  if (log) *log = results.error_log;
  if (max_relative_error) *max_relative_error = results.maximum_relative_error;
  return ok;
}

/// Wraps a cost function and adds `offset` to one entry of one Jacobian: a deliberately wrong
/// Jacobian, to show the check fails.
class CorruptedJacobian final : public ceres::CostFunction {
 public:
  CorruptedJacobian(const ceres::CostFunction* f, int block, int row, int col, double offset)
      : f_(f), block_(block), row_(row), col_(col), offset_(offset) {
    set_num_residuals(f->num_residuals());
    *mutable_parameter_block_sizes() = f->parameter_block_sizes();
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    if (!f_->Evaluate(x, r, J)) return false;
    if (J && J[block_]) J[block_][row_ * parameter_block_sizes()[block_] + col_] += offset_;
    return true;
  }

 private:
  const ceres::CostFunction* f_;
  int block_, row_, col_;
  double offset_;
};

}  // namespace roamer::estimation::testing
