#include "block_solver.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "roamer/estimation/linearization.h"
#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {

void BlockSolver::System::Reset(int n) {
  diag.resize(n);
  cols.resize(n);
  off.resize(n);
  g.resize(n);
  for (int k = 0; k < n; ++k) {
    diag[k].setZero();
    g[k].setZero();
    cols[k].clear();
    off[k].clear();
  }
  cost = 0.0;
}

BlockSolver::Mat15& BlockSolver::System::Off(int a, int b) {
  std::vector<int>& c = cols[a];
  for (size_t i = 0; i < c.size(); ++i) {
    if (c[i] == b) return off[a][i];
  }
  c.push_back(b);
  off[a].push_back(Mat15::Zero());
  return off[a].back();
}

bool BlockSolver::Handles(const Window& w, const std::vector<Term>& terms) {
  nodes_.clear();
  where_.clear();
  int k = 0;
  for (const auto& [t, n] : w.nodes()) {
    nodes_.push_back(n.get());
    where_[n->pose] = {k, 0};
    where_[n->vel] = {k, 6};
    where_[n->bias] = {k, 9};
    ++k;
  }
  if (nodes_.empty()) return false;
  for (const Term& term : terms) {
    if (term.cost == nullptr) return false;
    const std::vector<int32_t>& sizes = term.cost->parameter_block_sizes();
    if (sizes.size() != term.blocks.size()) return false;
    for (size_t i = 0; i < sizes.size(); ++i) {
      const auto it = where_.find(term.blocks[i]);
      if (it == where_.end()) return false;
      const int expect = it->second.col == 0 ? kPoseAmbientSize : it->second.col == 6 ? 3 : 6;
      if (sizes[i] != expect) return false;
    }
  }
  return true;
}

void BlockSolver::Begin(const BlockSolveOptions& o) {
  reuse_ = o.reuse_linearisations;
  threshold_ = reuse_ ? o.relinearize_threshold : 0.0;
  counts_ = SolveWork{};
}

bool BlockSolver::Accumulate(const std::vector<Term>& terms, System* sys) {
  const int N = static_cast<int>(nodes_.size());
  sys->Reset(N);
  ++pass_;
  ++counts_.linearisations;
  for (const Term& term : terms) {
    // The distinct nodes of the term, in time order (the order of its cached blocks: the window's
    // time order of the nodes never changes while they live).
    term_slots_.clear();
    term_nodes_.clear();
    for (double* b : term.blocks) {
      term_slots_.push_back(where_.at(b));
      term_nodes_.push_back(term_slots_.back().node);
    }
    std::sort(term_nodes_.begin(), term_nodes_.end());
    term_nodes_.erase(std::unique(term_nodes_.begin(), term_nodes_.end()), term_nodes_.end());
    term_pos_.clear();
    for (const Slot& s : term_slots_) {
      term_pos_.push_back(static_cast<int>(std::lower_bound(term_nodes_.begin(), term_nodes_.end(), s.node) -
                                           term_nodes_.begin()));
    }
    Linearisation* lin = &scratch_;
    bool evaluate = true;
    const Vec15* model_delta = nullptr;
    if (reuse_ && term.serial != 0) {
      const auto [it, inserted] = cache_.try_emplace(term.serial);
      lin = &it->second;
      lin->used = pass_;
      if (!inserted && lin->loss == term.loss && lin->blocks == term.blocks &&
          lin->kn == static_cast<int>(term_nodes_.size())) {
        bool same = true;
        const double* x0 = lin->x0.data();
        const std::vector<int32_t>& sizes = term.cost->parameter_block_sizes();
        for (size_t i = 0; i < term.blocks.size() && same; ++i) {
          same = std::memcmp(term.blocks[i], x0, sizeof(double) * sizes[i]) == 0;
          x0 += sizes[i];
        }
        if (same) {
          evaluate = false;
          ++counts_.terms_reused;
        } else if (threshold_ > 0.0 && Moved(*lin) < threshold_) {
          evaluate = false;
          model_delta = delta_.data();
          ++counts_.terms_linear_model;
        }
      }
    }
    if (evaluate) {
      // Uncached: straight into sys (no copy of the blocks); cached: into lin, then added.
      if (!Linearise(term, lin, lin == &scratch_ ? sys : nullptr)) return false;
      ++counts_.terms_evaluated;
      if (lin == &scratch_) continue;
    }
    AddTo(*lin, model_delta, sys);
  }
  return std::isfinite(sys->cost);
}

bool BlockSolver::Linearise(const Term& term, Linearisation* lin, System* direct) {
  // Marked unusable until it holds this evaluation.
  lin->blocks.clear();
  lin->kn = 0;
  const ceres::CostFunction& cost = *term.cost;
  const int m = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  const size_t nb = term.blocks.size();
  // Scratch grown to the largest term seen, never shrunk: no allocation per term.
  if (J_amb_.size() < nb) J_amb_.resize(nb);
  jac_ptrs_.resize(nb);
  x_ptrs_.assign(term.blocks.begin(), term.blocks.end());
  for (size_t i = 0; i < nb; ++i) {
    if (J_amb_[i].size() < static_cast<size_t>(m * sizes[i])) J_amb_[i].resize(m * sizes[i]);
    jac_ptrs_[i] = J_amb_[i].data();
  }
  if (r_.size() < static_cast<size_t>(m)) r_.resize(m);
  Eigen::Map<Eigen::VectorXd> r(r_.data(), m);
  if (!cost.Evaluate(x_ptrs_.data(), r.data(), jac_ptrs_.data())) return false;
  // The term's Jacobian per node (15 columns each, term_nodes_' order).
  const int kn = static_cast<int>(term_nodes_.size());
  if (J_.size() < static_cast<size_t>(m * 15 * kn)) J_.resize(m * 15 * kn);
  Eigen::Map<Eigen::MatrixXd> J(J_.data(), m, 15 * kn);
  J.setZero();
  for (size_t i = 0; i < nb; ++i) {
    const Slot s = term_slots_[i];
    const int p = term_pos_[i];
    // A pose block's tangent Jacobian is its first 6 ambient columns (PlusJacobian = [I6; 0],
    // pose_manifold.h); velocity and bias are Euclidean.
    const int tangent = TangentSizeOf(sizes[i]);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        J_amb(J_amb_[i].data(), m, sizes[i]);
    J.middleCols(15 * p + s.col, tangent) += J_amb.leftCols(tangent);
  }
  if (!r.allFinite() || !J.allFinite()) return false;
  const double sq = r.squaredNorm();
  if (term.loss != nullptr) {
    double rho[3];
    term.loss->Evaluate(sq, rho);
    lin->cost = 0.5 * rho[0];
    ApplyLossCorrection(*term.loss, r, J);
  } else {
    lin->cost = 0.5 * sq;
  }
  if (direct != nullptr) {
    // The products added in place give the same bits as formed apart and added (AddTo): each
    // is a sum over the residual rows added to the target once (the cache tests check it).
    direct->cost += lin->cost;
    for (int p = 0; p < kn; ++p) {
      const auto Jp = J.middleCols<15>(15 * p);
      const int a = term_nodes_[p];
      direct->g[a].noalias() += Jp.transpose() * r;
      direct->diag[a].noalias() += Jp.transpose() * Jp;
      for (int q = p + 1; q < kn; ++q) {
        direct->Off(a, term_nodes_[q]).noalias() += Jp.transpose() * J.middleCols<15>(15 * q);
      }
    }
    return true;
  }
  lin->g.resize(kn);
  lin->H.resize(kn * (kn + 1) / 2);
  int h = 0;
  for (int p = 0; p < kn; ++p) {
    const auto Jp = J.middleCols<15>(15 * p);
    lin->g[p].noalias() = Jp.transpose() * r;
    lin->H[h++].noalias() = Jp.transpose() * Jp;
    for (int q = p + 1; q < kn; ++q) lin->H[h++].noalias() = Jp.transpose() * J.middleCols<15>(15 * q);
  }
  size_t total = 0;
  for (size_t i = 0; i < nb; ++i) total += sizes[i];
  lin->x0.resize(total);
  double* x0 = lin->x0.data();
  for (size_t i = 0; i < nb; ++i) {
    std::copy(term.blocks[i], term.blocks[i] + sizes[i], x0);
    x0 += sizes[i];
  }
  lin->loss = term.loss;
  lin->blocks.assign(term.blocks.begin(), term.blocks.end());
  lin->kn = kn;
  return true;
}

double BlockSolver::Moved(const Linearisation& lin) {
  delta_.resize(lin.kn);
  for (Vec15& d : delta_) d.setZero();
  const double* x0 = lin.x0.data();
  for (size_t i = 0; i < lin.blocks.size(); ++i) {
    const double* b = lin.blocks[i];
    const Slot s = term_slots_[i];
    Vec15& d = delta_[term_pos_[i]];
    if (s.col == 0) {
      d.head<6>() = PoseMinus(b, x0);
      x0 += kPoseAmbientSize;
    } else {
      const int n = s.col == 6 ? 3 : 6;
      for (int i = 0; i < n; ++i) d[s.col + i] = b[i] - x0[i];
      x0 += n;
    }
  }
  double moved = 0.0;
  for (const Vec15& d : delta_) {
    if (!d.allFinite()) return std::numeric_limits<double>::infinity();
    moved = std::max(moved, d.cwiseAbs().maxCoeff());
  }
  return moved;
}

void BlockSolver::AddTo(const Linearisation& lin, const Vec15* delta, System* sys) {
  const int kn = lin.kn;
  double cost = lin.cost;
  if (delta != nullptr) {
    // The quadratic model about x0: g = g0 + H0 δ, cost = c0 + g0ᵀδ + ½ δᵀH0δ.
    Hd_.resize(kn);
    for (Vec15& v : Hd_) v.setZero();
    int h = 0;
    for (int p = 0; p < kn; ++p) {
      Hd_[p].noalias() += lin.H[h++] * delta[p];
      for (int q = p + 1; q < kn; ++q, ++h) {
        Hd_[p].noalias() += lin.H[h] * delta[q];
        Hd_[q].noalias() += lin.H[h].transpose() * delta[p];
      }
    }
    for (int p = 0; p < kn; ++p) cost += lin.g[p].dot(delta[p]) + 0.5 * delta[p].dot(Hd_[p]);
  }
  sys->cost += cost;
  int h = 0;
  for (int p = 0; p < kn; ++p) {
    const int a = term_nodes_[p];
    if (delta != nullptr) {
      sys->g[a] += lin.g[p] + Hd_[p];
    } else {
      sys->g[a] += lin.g[p];
    }
    sys->diag[a] += lin.H[h++];
    for (int q = p + 1; q < kn; ++q) sys->Off(a, term_nodes_[q]) += lin.H[h++];
  }
}

void BlockSolver::DropUnusedSince(uint64_t since) {
  for (auto it = cache_.begin(); it != cache_.end();) {
    if (it->second.used < since) {
      it = cache_.erase(it);
    } else {
      ++it;
    }
  }
}

bool BlockSolver::Eliminate(const System& sys, double radius, std::vector<Vec15>* delta,
                            Mat15* info_newest) {
  const int N = static_cast<int>(nodes_.size());
  work_ = sys;
  if (std::isfinite(radius)) {
    for (int k = 0; k < N; ++k) {
      for (int i = 0; i < 15; ++i) {
        work_.diag[k](i, i) += std::clamp(sys.diag[k](i, i), 1e-6, 1e32) / radius;
      }
    }
  }
  llt_.resize(N);
  rhs_.resize(N);
  for (int k = 0; k < N; ++k) rhs_[k] = -sys.g[k];
  // Block Cholesky H = UᵀU in time order: U_kk = L_kᵀ (H_kk = L_k L_kᵀ after the updates from
  // older nodes), U_kj = L_k⁻¹ H_kj (stored over H_kj), H_ab −= U_kaᵀ U_kb; forward y_k = L_k⁻¹ b_k
  // with b_a −= U_kaᵀ y_k; back δ_k = L_k⁻ᵀ (y_k − Σ_j U_kj δ_j). One triangular solve per block
  // instead of H_kk⁻¹'s two.
  for (int k = 0; k < N; ++k) {
    if (info_newest != nullptr && k == N - 1) {
      *info_newest = work_.diag[k];
      if (delta == nullptr) return true;
    }
    llt_[k].compute(work_.diag[k]);
    if (llt_[k].info() != Eigen::Success) return false;
    const auto L = llt_[k].matrixL();
    const std::vector<int>& cols = work_.cols[k];
    std::vector<Mat15>& U = work_.off[k];
    for (Mat15& u : U) L.solveInPlace(u);
    L.solveInPlace(rhs_[k]);
    const Vec15& y = rhs_[k];
    for (size_t i = 0; i < cols.size(); ++i) {
      const int a = cols[i];
      rhs_[a].noalias() -= U[i].transpose() * y;
      work_.diag[a].noalias() -= U[i].transpose().lazyProduct(U[i]);
      for (size_t j = 0; j < cols.size(); ++j) {
        if (a < cols[j]) work_.Off(a, cols[j]).noalias() -= U[i].transpose().lazyProduct(U[j]);
      }
    }
  }
  if (delta == nullptr) return true;
  delta->resize(N);
  for (int k = N - 1; k >= 0; --k) {
    Vec15 v = rhs_[k];
    const std::vector<int>& cols = work_.cols[k];
    for (size_t j = 0; j < cols.size(); ++j) v.noalias() -= work_.off[k][j] * (*delta)[cols[j]];
    llt_[k].matrixU().solveInPlace(v);
    (*delta)[k] = v;
  }
  for (const Vec15& d : *delta) {
    if (!d.allFinite()) return false;
  }
  return true;
}

void BlockSolver::SaveState() {
  saved_.resize(16 * nodes_.size());
  double* s = saved_.data();
  for (const Node* n : nodes_) {
    std::copy(n->pose, n->pose + 7, s);
    std::copy(n->vel, n->vel + 3, s + 7);
    std::copy(n->bias, n->bias + 6, s + 10);
    s += 16;
  }
}

void BlockSolver::RestoreState() {
  const double* s = saved_.data();
  for (Node* n : nodes_) {
    std::copy(s, s + 7, n->pose);
    std::copy(s + 7, s + 10, n->vel);
    std::copy(s + 10, s + 16, n->bias);
    s += 16;
  }
}

void BlockSolver::ApplyStep(const std::vector<Vec15>& delta) {
  PoseManifold manifold;
  double pose[7];
  for (size_t k = 0; k < nodes_.size(); ++k) {
    Node& n = *nodes_[k];
    const Vec15& d = delta[k];
    manifold.Plus(n.pose, d.data(), pose);
    std::copy(pose, pose + 7, n.pose);
    for (int i = 0; i < 3; ++i) n.vel[i] += d[6 + i];
    for (int i = 0; i < 6; ++i) n.bias[i] += d[9 + i];
  }
}

BlockSolveSummary BlockSolver::Solve(const std::vector<Term>& terms, const BlockSolveOptions& o) {
  BlockSolveSummary out;
  const int N = static_cast<int>(nodes_.size());
  Begin(o);
  const uint64_t first_pass = pass_ + 1;
  const auto finish = [&]() {
    out.work = counts_;
    // The entries of terms that left the window or were replaced go.
    DropUnusedSince(first_pass);
  };
  if (!Accumulate(terms, &sys_)) {
    finish();
    return out;
  }
  out.initial_cost = sys_.cost;
  out.iterations = 1;
  auto max_gradient = [](const System& s) {
    double m = 0.0;
    for (const Vec15& g : s.g) m = std::max(m, g.cwiseAbs().maxCoeff());
    return m;
  };
  double radius = o.initial_trust_region_radius;
  double decrease_factor = 2.0;
  out.converged = max_gradient(sys_) <= 1e-10;
  std::vector<Vec15> delta;
  for (int step = 0; step < o.max_iterations && !out.converged; ++step) {
    ++out.iterations;
    if (!Eliminate(sys_, radius, &delta, nullptr)) {
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      continue;
    }
    // Model decrease −(gᵀδ + ½ δᵀHδ) with the undamped H.
    double g_delta = 0.0, dHd = 0.0, delta_sq = 0.0, x_sq = 0.0;
    for (int k = 0; k < N; ++k) {
      g_delta += sys_.g[k].dot(delta[k]);
      dHd += delta[k].dot(sys_.diag[k] * delta[k]);
      for (size_t j = 0; j < sys_.cols[k].size(); ++j) {
        dHd += 2.0 * delta[k].dot(sys_.off[k][j] * delta[sys_.cols[k][j]]);
      }
      delta_sq += delta[k].squaredNorm();
      const Node& n = *nodes_[k];
      for (int i = 0; i < 7; ++i) x_sq += n.pose[i] * n.pose[i];
      for (int i = 0; i < 3; ++i) x_sq += n.vel[i] * n.vel[i];
      for (int i = 0; i < 6; ++i) x_sq += n.bias[i] * n.bias[i];
    }
    if (std::sqrt(delta_sq) <= 1e-8 * (std::sqrt(x_sq) + 1e-8)) {
      out.converged = true;
      break;
    }
    const double model_decrease = -(g_delta + 0.5 * dHd);
    SaveState();
    ApplyStep(delta);
    const bool evaluated = Accumulate(terms, &trial_);
    const double actual_decrease = evaluated ? sys_.cost - trial_.cost : 0.0;
    const double rho = model_decrease > 0.0 ? actual_decrease / model_decrease : -1.0;
    if (evaluated && rho > 1e-3) {
      const double old_cost = sys_.cost;
      std::swap(sys_, trial_);
      radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
      decrease_factor = 2.0;
      if (std::abs(actual_decrease) <= 1e-6 * old_cost || max_gradient(sys_) <= 1e-10) out.converged = true;
    } else {
      RestoreState();
      radius /= decrease_factor;
      decrease_factor *= 2.0;
    }
  }
  out.final_cost = sys_.cost;
  out.usable = std::isfinite(out.final_cost);
  if (o.compute_covariance) {
    const auto t_cov = std::chrono::steady_clock::now();
    out.has_covariance = CovarianceFrom(sys_, &out.pose_cov_tangent, &out.vel_cov);
    out.covariance_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cov).count();
  }
  finish();
  return out;
}

bool BlockSolver::CovarianceFrom(const System& sys, Mat6* pose_cov, Mat3* vel_cov) {
  Mat15 info;
  if (!Eliminate(sys, std::numeric_limits<double>::infinity(), nullptr, &info)) return false;
  const Mat15 sym = 0.5 * (info + info.transpose());
  const Eigen::LLT<Mat15> llt(sym);
  if (llt.info() != Eigen::Success) return false;
  const Mat15 cov = llt.solve(Mat15::Identity());
  if (!cov.allFinite()) return false;
  *pose_cov = cov.topLeftCorner<6, 6>();
  *vel_cov = cov.block<3, 3>(6, 6);
  return true;
}

bool BlockSolver::NewestCovariance(const std::vector<Term>& terms, Mat6* pose_cov, Mat3* vel_cov) {
  // After another solver's steps every node has moved: nothing to reuse.
  BlockSolveOptions fresh;
  fresh.reuse_linearisations = false;
  Begin(fresh);
  if (!Accumulate(terms, &sys_)) return false;
  return CovarianceFrom(sys_, pose_cov, vel_cov);
}

bool BlockSolver::Linearize(const std::vector<Term>& terms, const BlockSolveOptions& o, double* cost,
                            std::vector<Vec15>* gradient, SolveWork* work) {
  Begin(o);
  const bool ok = Accumulate(terms, &sys_);
  *work = counts_;
  if (!ok) return false;
  *cost = sys_.cost;
  *gradient = sys_.g;
  return true;
}

}  // namespace roamer::estimation
