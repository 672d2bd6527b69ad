#include "roamer/estimation/linearization.h"

#include <algorithm>
#include <cmath>

#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

namespace {
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

int TangentSizeOf(int ambient_size) {
  return ambient_size == kPoseAmbientSize ? kPoseTangentSize : ambient_size;
}

// Triggs et al., "Bundle Adjustment — A Modern Synthesis", Sec. 4.3, as Ceres implements it.
void ApplyLossCorrection(const ceres::LossFunction& loss, Eigen::Ref<Eigen::VectorXd> r,
                         Eigen::Ref<Eigen::MatrixXd> J) {
  const double sq_norm = r.squaredNorm();
  double rho[3];
  loss.Evaluate(sq_norm, rho);
  const double sqrt_rho1 = std::sqrt(std::max(rho[1], 0.0));
  if (sq_norm == 0.0 || rho[2] <= 0.0) {
    J *= sqrt_rho1;
    r *= sqrt_rho1;
    return;
  }
  const double D = 1.0 + 2.0 * sq_norm * rho[2] / rho[1];
  const double alpha = 1.0 - std::sqrt(D);
  const double alpha_sq_norm = alpha / sq_norm;
  J = sqrt_rho1 * (J - alpha_sq_norm * r * (r.transpose() * J));
  r *= sqrt_rho1 / (1.0 - alpha);
}

Status Linearize(const ceres::CostFunction& cost, const ceres::LossFunction* loss,
                 const std::vector<double*>& blocks, LinearizedTerm* out) {
  const int m = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  const size_t nb = blocks.size();
  std::vector<RowMat> J_amb(nb);
  std::vector<double*> jp(nb);
  out->col.assign(nb, 0);
  out->tangent.assign(nb, 0);
  int cols = 0;
  for (size_t i = 0; i < nb; ++i) {
    J_amb[i].setZero(m, sizes[i]);
    jp[i] = J_amb[i].data();
    out->col[i] = cols;
    out->tangent[i] = TangentSizeOf(sizes[i]);
    cols += out->tangent[i];
  }
  out->r.resize(m);
  std::vector<const double*> xp(blocks.begin(), blocks.end());
  if (!cost.Evaluate(xp.data(), out->r.data(), jp.data())) {
    return Status::Error("cost function evaluation failed");
  }
  out->J.resize(m, cols);
  PoseManifold pose_manifold;
  for (size_t i = 0; i < nb; ++i) {
    const int amb = sizes[i];
    const int tan = out->tangent[i];
    if (amb == kPoseAmbientSize) {
      RowMat P(amb, tan);
      pose_manifold.PlusJacobian(blocks[i], P.data());
      out->J.middleCols(out->col[i], tan) = J_amb[i] * P;
    } else {
      out->J.middleCols(out->col[i], tan) = J_amb[i];
    }
  }
  if (!out->r.allFinite() || !out->J.allFinite()) {
    return Status::Error("non-finite residual or Jacobian");
  }
  if (loss != nullptr) ApplyLossCorrection(*loss, out->r, out->J);
  return Status::Ok();
}

}  // namespace roamer::estimation
