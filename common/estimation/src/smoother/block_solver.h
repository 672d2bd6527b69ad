#pragma once
// The window's own Levenberg-Marquardt solve, in place of rebuilding a ceres::Problem each update.
//
// The window's information H = JᵀJ is block-sparse over nodes: IMU and standstill terms join
// neighbours, a LiDAR term joins the nodes of two consecutive scans, radar terms sit on one node,
// the anchor and the marginalisation prior on the oldest few. Ordered by time, a node's later
// neighbours are few, so block Cholesky in time order (eliminate node k, H_ab −= H_kaᵀ H_kk⁻¹ H_kb
// over k's later neighbours a ≤ b) has fill only among those neighbours: a few 15×15 products per
// node and iteration, against Ceres' per-solve preprocessing, sparse JᵀJ product and CHOLMOD
// analysis of the same matrix (measured on the grid policy: 58% of an update in ceres::Solve, a
// third of it in the sparse linear algebra). What elimination in time order leaves of the newest
// node is its information given everything older: its inverse is the newest node's marginal
// covariance, so the covariance costs one undamped elimination at the final linearisation and no
// second pass over the terms.
//
// The step is Ceres' Levenberg-Marquardt (trust_region_minimizer.cc, levenberg_marquardt_strategy.cc):
// (H + diag(H)/μ) δ = −g with diag(H) clamped to [1e-6, 1e32], step quality
// ρ = (actual cost decrease) / (model decrease), accepted for ρ > 1e-3, μ ← μ / max(1/3, 1 − (2ρ−1)³)
// on success, μ ← μ / ν, ν ← 2ν on failure; stops on |Δcost| ≤ 1e-6·cost, ‖δ‖ ≤ 1e-8 (‖x‖ + 1e-8),
// max |g| ≤ 1e-10 or the iteration cap. The residuals and Jacobians are the factors' own (analytic,
// tangent [δθ; δp] through the [I; 0] convention of pose_manifold.h), the robust loss applied as
// Ceres' Corrector does (linearization.h). Deterministic: terms and nodes in a fixed order, one
// thread. Internal to roamer_estimation.
//
// Linearisations kept across evaluations. Each term's contribution (its cost ½ρ, its gradient
// blocks g_p = J̃_pᵀ r̃ and information blocks H_pq = J̃_pᵀ J̃_q over its nodes, after the loss
// correction) is cached with the values of its blocks and the cost function's serial (window.h
// OwnedCost: a replaced or changed function has a new serial, so a stale entry is never hit; an
// entry not used by a solve is dropped). A term whose blocks are bitwise where its cache was taken
// adds the cached blocks: the same numbers the evaluation would give, so the solve is unchanged bit
// for bit; it pays at least in the first evaluation of a solve, where the old nodes still sit where
// the last solve left them. With relinearize_threshold τ > 0 (iSAM2's fluid relinearisation,
// Kaess et al. 2012, Sec. 5), a term whose blocks all moved less than τ in every tangent component
// since its linearisation point x₀ (δ = x ⊟ x₀: pose [δθ rad; δp m] by PoseManifold's Minus,
// velocity m/s, bias m/s² and rad/s) is not evaluated: its contribution is the quadratic model
// about x₀ the LM step itself assumes, cost c₀ + g₀ᵀδ + ½ δᵀH₀δ, gradient g₀ + H₀δ, information H₀;
// the term is evaluated afresh (and its cache moved) once a component exceeds τ.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <chrono>
#include <unordered_map>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/estimation/smoother.h"
#include "window.h"

namespace roamer::estimation {

struct BlockSolveOptions {
  int max_iterations = 4;
  double initial_trust_region_radius = 1e4;
  bool compute_covariance = true;  ///< newest node's covariance at the solution
  /// Reuse a term's cached linearisation when its blocks are bitwise unchanged (same result).
  bool reuse_linearisations = true;
  /// τ ≥ 0: terms whose blocks moved less than τ per tangent component use their linear model
  /// (file comment); 0: every moved term is evaluated. Needs reuse_linearisations.
  double relinearize_threshold = 0.0;
};

struct BlockSolveSummary {
  int iterations = 0;          ///< as Ceres counts them: the initial evaluation plus each step tried
  bool usable = false;         ///< the window holds a finite solution
  bool converged = false;      ///< a tolerance was met within the cap
  double initial_cost = 0.0, final_cost = 0.0;  ///< ½ Σ ρ(‖r‖²)
  bool has_covariance = false;
  double covariance_time_s = 0.0;        ///< wall time of the covariance's elimination
  Mat6 pose_cov_tangent = Mat6::Zero();  ///< newest node, over the pose tangent [δθ; δp]
  Mat3 vel_cov = Mat3::Zero();           ///< newest node, world
  SolveWork work;
};

class BlockSolver {
 public:
  using Mat15 = Eigen::Matrix<double, 15, 15>;
  using Vec15 = Eigen::Matrix<double, 15, 1>;

  /// Whether every term's blocks are node blocks of w (the solver handles nothing else; the
  /// smoother falls back to Ceres for a term on any other block).
  bool Handles(const Window& w, const std::vector<Term>& terms);
  /// Optimises the node blocks of the window last given to Handles() in place over `terms` (all
  /// of them: measurements, prior, anchor); Handles() must have been true for the same terms.
  BlockSolveSummary Solve(const std::vector<Term>& terms, const BlockSolveOptions& o);
  /// The newest node's marginal covariance (pose over [δθ; δp], velocity) at the nodes' current
  /// values, by the same undamped elimination Solve() ends with: for a window another solver
  /// optimised (Ceres), in place of covariance.h's pass, which builds its blocks in maps per term.
  /// Handles() must have been true for the same terms; false if the information is not positive
  /// definite or the terms do not evaluate.
  bool NewestCovariance(const std::vector<Term>& terms, Mat6* pose_cov, Mat3* vel_cov);
  /// One pass over `terms` at the nodes' current values as Solve() makes each (the options' reuse
  /// and relinearize_threshold; the cache is kept): the cost ½ Σ ρ, the gradient per node in time
  /// order, and the pass's counts in `work`. For tests; Handles() first.
  bool Linearize(const std::vector<Term>& terms, const BlockSolveOptions& o, double* cost,
                 std::vector<Vec15>* gradient, SolveWork* work);

 private:
  struct Slot {
    int node = 0;  ///< time-order index
    int col = 0;   ///< 0 pose, 6 velocity, 9 bias
  };
  /// H and g over the nodes, block rows: diagonal, and upper off-diagonal blocks (j > k) as a
  /// short list per row.
  struct System {
    std::vector<Mat15> diag;
    std::vector<std::vector<int>> cols;
    std::vector<std::vector<Mat15>> off;
    std::vector<Vec15> g;
    double cost = 0.0;
    void Reset(int n);
    Mat15& Off(int a, int b);  ///< a < b, created zero if absent
  };

  /// One term's linearisation, as cached (file comment).
  struct Linearisation {
    const ceres::LossFunction* loss = nullptr;
    std::vector<double*> blocks;  ///< the term's blocks, in its order
    std::vector<double> x0;       ///< their values at the linearisation, concatenated
    int kn = 0;                   ///< distinct nodes of the term
    double cost = 0.0;            ///< ½ ρ(‖r‖²)
    std::vector<Vec15> g;         ///< per node, in time order
    std::vector<Mat15> H;         ///< upper blocks (p, q ≥ p), row after row
    uint64_t used = 0;            ///< the last pass that used it
  };
  /// Takes the options' reuse and threshold for the passes that follow; counts from zero.
  void Begin(const BlockSolveOptions& o);
  /// Linearises every term at the nodes' current values into `sys` (cached linearisations as
  /// Begin() allowed); false on a failed or non-finite evaluation.
  bool Accumulate(const std::vector<Term>& terms, System* sys);
  /// Evaluates `term` at the current values into `lin` (x0, cost, g, H), or with `direct` adds
  /// its blocks to direct instead (lin keeps only the cost); term_slots_, term_pos_ and
  /// term_nodes_ are the term's.
  bool Linearise(const Term& term, Linearisation* lin, System* direct);
  /// Adds lin's blocks to sys, moved by the linear model over delta_ (nullptr: as cached).
  void AddTo(const Linearisation& lin, const Vec15* delta, System* sys);
  /// max over the term's tangent components of |x ⊟ x0| into delta_ per node (lin is the current
  /// term's: term_slots_, term_pos_); +inf when a block is non-finite.
  double Moved(const Linearisation& lin);
  /// Drops the cache entries no pass used since `since`.
  void DropUnusedSince(uint64_t since);
  /// Solves (H + damping) δ = −g by block elimination in time order (damping: diag(H)/μ, or none
  /// for μ = ∞); with info_newest, the newest node's information left after eliminating the rest.
  bool Eliminate(const System& sys, double radius, std::vector<Vec15>* delta, Mat15* info_newest);
  /// The newest node's covariance from the information in sys (no damping).
  bool CovarianceFrom(const System& sys, Mat6* pose_cov, Mat3* vel_cov);
  void SaveState();
  void RestoreState();
  void ApplyStep(const std::vector<Vec15>& delta);

  bool reuse_ = false;
  double threshold_ = 0.0;
  uint64_t pass_ = 0;
  SolveWork counts_;  ///< the work since Begin()
  std::unordered_map<uint64_t, Linearisation> cache_;  ///< by Term::serial
  Linearisation scratch_;                              ///< for terms without a serial
  std::vector<Vec15> delta_;                           ///< Moved()'s tangent delta per term node
  std::vector<Vec15> Hd_;                              ///< AddTo()'s H₀δ per term node

  std::vector<Node*> nodes_;
  std::unordered_map<const double*, Slot> where_;
  System sys_, trial_;
  // Elimination scratch, kept across solves.
  System work_;
  std::vector<Eigen::LLT<Mat15>> llt_;
  std::vector<Vec15> rhs_;
  std::vector<double> saved_;
  // Per-term scratch.
  std::vector<double> r_, J_;               ///< residual; Jacobian per node, column-major
  std::vector<std::vector<double>> J_amb_;  ///< per block, ambient, row-major (Ceres' layout)
  std::vector<double*> jac_ptrs_;
  std::vector<const double*> x_ptrs_;
  std::vector<Slot> term_slots_;  ///< the term's blocks' slots, in its block order
  std::vector<int> term_pos_;     ///< each block's node as an index into term_nodes_
  std::vector<int> term_nodes_;
};

}  // namespace roamer::estimation
