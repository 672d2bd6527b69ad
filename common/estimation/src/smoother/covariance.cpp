// Marginal covariance of the newest node's pose and velocity from the window's information
// H = JᵀJ at the solution (loss-corrected as Ceres does), by block elimination in time order:
// each term's Jacobian is split into per-node 15-column blocks ([δθ δp | δv | δb], tangent),
// H is kept as 15×15 blocks per connected node pair, and nodes are eliminated oldest first,
// H_ab −= H_kaᵀ H_kk⁻¹ H_kb over the later neighbours a, b of node k. The graph is nearly a
// chain (IMU between neighbours, LiDAR between consecutive scan nodes, the priors on the oldest),
// so this costs a few 15×15 products per node, against a sparse JᵀJ and Cholesky of the whole
// window (measured: 0.58 ms of a 2.05 ms update). What is left of the newest node is its
// information; the pose/velocity part of its inverse is the marginal covariance.
// Extra Euclidean blocks (the calibration states, tied to every radar factor) form one more
// 15-column "node" after the newest, padded with unit information on its unused columns (they
// couple to nothing, so the padding changes no other entry); it is never eliminated, and the
// joint inverse of what is left (newest node, extra) gives both marginals.
#include "covariance.h"

#include <Eigen/Cholesky>

#include <map>
#include <unordered_map>
#include <utility>

#include "roamer/estimation/linearization.h"

namespace roamer::estimation {

bool NewestNodeCovariance(const Window& w, const std::vector<Term>& terms, Mat6* pose_cov,
                          Mat3* vel_cov, const std::vector<std::pair<double*, int>>& extra,
                          Eigen::MatrixXd* extra_cov) {
  using Mat15 = Eigen::Matrix<double, 15, 15>;
  std::unordered_map<const double*, std::pair<int, int>> where;  // block → (node index, column)
  int N = 0;
  for (const auto& [t, node] : w.nodes()) {
    where[node->pose] = {N, 0};
    where[node->vel] = {N, 6};
    where[node->bias] = {N, 9};
    ++N;
  }
  if (N == 0) return false;
  std::map<std::pair<int, int>, Mat15> H;  // (a ≤ b)
  int extra_cols = 0;
  for (const auto& [block, size] : extra) {
    where[block] = {N, extra_cols};
    extra_cols += size;
  }
  if (extra_cols > 15) return false;
  if (!extra.empty()) {
    Mat15 pad = Mat15::Zero();
    for (int i = extra_cols; i < 15; ++i) pad(i, i) = 1.0;
    H[{N, N}] = pad;
  }
  LinearizedTerm lin;
  for (const Term& term : terms) {
    if (!Linearize(*term.cost, term.loss, term.blocks, &lin)) return false;
    const int m = static_cast<int>(lin.r.size());
    // Per-node Jacobians (a node may appear through several of its blocks).
    std::map<int, Eigen::Matrix<double, Eigen::Dynamic, 15>> Jn;
    for (size_t i = 0; i < term.blocks.size(); ++i) {
      const auto it = where.find(term.blocks[i]);
      if (it == where.end()) return false;
      auto& Ji = Jn[it->second.first];
      if (Ji.rows() == 0) Ji.setZero(m, 15);
      Ji.middleCols(it->second.second, lin.tangent[i]) += lin.J.middleCols(lin.col[i], lin.tangent[i]);
    }
    for (auto ia = Jn.begin(); ia != Jn.end(); ++ia) {
      for (auto ib = ia; ib != Jn.end(); ++ib) {
        auto [it, fresh] = H.try_emplace({ia->first, ib->first});
        if (fresh) it->second.setZero();
        it->second.noalias() += ia->second.transpose() * ib->second;
      }
    }
  }
  // Eliminate the older nodes.
  for (int k = 0; k + 1 < N; ++k) {
    auto kk = H.find({k, k});
    if (kk == H.end()) return false;
    const Eigen::LLT<Mat15> llt(kk->second);
    if (llt.info() != Eigen::Success) return false;
    std::vector<std::pair<int, Mat15>> nb;  // later neighbours: (index, H_k,index)
    for (auto it = H.lower_bound({k, k + 1}); it != H.end() && it->first.first == k; ++it)
      nb.push_back({it->first.second, it->second});
    std::vector<Mat15> S_inv_Hkb(nb.size());
    for (size_t j = 0; j < nb.size(); ++j) S_inv_Hkb[j] = llt.solve(nb[j].second);
    for (size_t i = 0; i < nb.size(); ++i) {
      for (size_t j = i; j < nb.size(); ++j) {
        const int a = nb[i].first, b = nb[j].first;  // a ≤ b (map order)
        auto [it, fresh] = H.try_emplace({a, b});
        if (fresh) it->second.setZero();
        it->second.noalias() -= nb[i].second.transpose() * S_inv_Hkb[j];
      }
    }
    H.erase(H.lower_bound({k, k}), H.lower_bound({k + 1, 0}));
  }
  if (!extra.empty()) {
    using Mat30 = Eigen::Matrix<double, 30, 30>;
    const auto aa = H.find({N - 1, N - 1}), ab = H.find({N - 1, N}), bb = H.find({N, N});
    if (aa == H.end() || bb == H.end()) return false;
    Mat30 info = Mat30::Zero();
    info.topLeftCorner<15, 15>() = aa->second;
    info.bottomRightCorner<15, 15>() = bb->second;
    if (ab != H.end()) {
      info.topRightCorner<15, 15>() = ab->second;
      info.bottomLeftCorner<15, 15>() = ab->second.transpose();
    }
    info = 0.5 * (info + info.transpose()).eval();
    const Eigen::LLT<Mat30> llt(info);
    if (llt.info() != Eigen::Success) return false;
    const Mat30 cov = llt.solve(Mat30::Identity());
    if (!cov.allFinite()) return false;
    *pose_cov = cov.topLeftCorner<6, 6>();
    *vel_cov = cov.block<3, 3>(6, 6);
    if (extra_cov) *extra_cov = cov.block(15, 15, extra_cols, extra_cols);
    return true;
  }
  auto nn = H.find({N - 1, N - 1});
  if (nn == H.end()) return false;
  const Mat15 info = 0.5 * (nn->second + nn->second.transpose());
  const Eigen::LLT<Mat15> llt(info);
  if (llt.info() != Eigen::Success) return false;
  const Mat15 cov = llt.solve(Mat15::Identity());
  if (!cov.allFinite()) return false;
  *pose_cov = cov.topLeftCorner<6, 6>();
  *vel_cov = cov.block<3, 3>(6, 6);
  return true;
}

}  // namespace roamer::estimation
