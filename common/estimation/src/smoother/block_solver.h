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
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <chrono>
#include <unordered_map>
#include <vector>

#include "roamer/core/lie.h"
#include "window.h"

namespace roamer::estimation {

struct BlockSolveOptions {
  int max_iterations = 4;
  double initial_trust_region_radius = 1e4;
  bool compute_covariance = true;  ///< newest node's covariance at the solution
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

  /// Linearises every term at the nodes' current values into `sys`; false on a failed or
  /// non-finite evaluation.
  bool Accumulate(const std::vector<Term>& terms, System* sys);
  /// Solves (H + damping) δ = −g by block elimination in time order (damping: diag(H)/μ, or none
  /// for μ = ∞); with info_newest, the newest node's information left after eliminating the rest.
  bool Eliminate(const System& sys, double radius, std::vector<Vec15>* delta, Mat15* info_newest);
  /// The newest node's covariance from the information in sys (no damping).
  bool CovarianceFrom(const System& sys, Mat6* pose_cov, Mat3* vel_cov);
  void SaveState();
  void RestoreState();
  void ApplyStep(const std::vector<Vec15>& delta);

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
  std::vector<int> term_nodes_;
};

}  // namespace roamer::estimation
