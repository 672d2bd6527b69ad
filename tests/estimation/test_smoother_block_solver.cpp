// The block solver's cached linearisations (common/estimation/src/smoother/block_solver.h): GIVEN a
// small window of IMU, LiDAR and prior terms, WHEN it is solved with the cache (and the
// relinearisation threshold at 0) and without, THEN every node is the same bit for bit, also after
// a term is replaced or changed in place while the nodes did not move; and the linear model a term
// adds below the threshold agrees with a fresh evaluation to second order in the nodes' motion,
// while a node moved past the threshold is evaluated afresh.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/estimation/imu_factor.h"
#include "roamer/estimation/imu_preintegration.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "smoother/block_solver.h"
#include "smoother/window.h"

namespace roamer::estimation {
namespace {

constexpr double kGravity = 9.81;
constexpr int kNodes = 5;
constexpr double kDt = 0.1;

/// A window of kNodes nodes 0.1 s apart, an IMU factor between neighbours (constant specific
/// force and rate), a Huber LiDAR factor between neighbours, a velocity-bias prior and the gauge
/// anchor on the first node. consistent: the nodes are where the IMU puts them and the LiDAR and
/// priors measure them, so every residual is zero at the start; otherwise they are perturbed.
struct Problem {
  Window w;
  std::vector<Node*> nodes;
  std::vector<std::unique_ptr<ImuPreintegration>> pre;
  std::vector<OwnedCost> imu, lidar;
  OwnedCost prior, anchor;
  mutable ceres::HuberLoss huber{1.0};

  explicit Problem(bool consistent) {
    const Vec3 f_imu(0.4, 0.1, kGravity), w_imu(0.02, -0.01, 0.15);
    const Vec3 g_world(0, 0, -kGravity);
    Pose3 T;
    Vec3 v(8.0, 0.0, 0.0);
    for (int k = 0; k < kNodes; ++k) {
      auto n = std::make_unique<Node>();
      n->t_ns = static_cast<int64_t>(k) * 100000000;
      PoseToBlock(T, n->pose);
      for (int i = 0; i < 3; ++i) n->vel[i] = v[i];
      nodes.push_back(w.Insert(std::move(n)));
      if (k + 1 == kNodes) break;
      auto p = std::make_unique<ImuPreintegration>(Vec3::Zero(), Vec3::Zero(), ImuNoiseParams{});
      for (int s = 0; s < 10; ++s) p->Integrate(f_imu, w_imu, kDt / 10);
      // Forster et al. (2017) eq. 33 at the linearisation biases: the IMU residual's zero.
      const Pose3 T_next{T.R * p->dR(), T.p + v * kDt + 0.5 * g_world * kDt * kDt + T.R * p->dp()};
      v = v + g_world * kDt + T.R * p->dv();
      T = T_next;
      pre.push_back(std::move(p));
    }
    for (int k = 0; k + 1 < kNodes; ++k) {
      imu.emplace_back(std::make_unique<ImuFactor>(pre[k].get(), kGravity));
      const Pose3 Ta = PoseFromBlock(nodes[k]->pose), Tb = PoseFromBlock(nodes[k + 1]->pose);
      Pose3 T_ab = Ta.Inverse() * Tb;
      if (!consistent) T_ab = T_ab * ExpSE3((Vec6() << 0.003, -0.002, 0.004, 0.05, -0.03, 0.02).finished());
      lidar.emplace_back(MakeLidarFactor(T_ab, Mat6::Identity() * 1e-4));
    }
    Eigen::Matrix<double, 9, 9> vb_cov = Eigen::Matrix<double, 9, 9>::Identity() * 1e-2;
    prior = MakeVelocityBiasPriorFactor(Vec3(8.0, 0.0, 0.0), Vec3::Zero(), Vec3::Zero(), vb_cov);
    anchor = MakeGaugeAnchorFactor(PoseFromBlock(nodes[0]->pose));
    if (!consistent) {
      // Start the solve away from the optimum, as a new node's strapdown guess is.
      for (int k = 1; k < kNodes; ++k) {
        nodes[k]->pose[0] += 0.02 * k;
        nodes[k]->pose[4] += 0.001 * k;
        nodes[k]->vel[1] += 0.05 * k;
        nodes[k]->bias[2] += 0.01;
      }
    }
  }

  std::vector<Term> Terms() const {
    std::vector<Term> t;
    for (int k = 0; k + 1 < kNodes; ++k) {
      Node& a = *nodes[k];
      Node& b = *nodes[k + 1];
      t.push_back({imu[k].get(), nullptr, 0.0, {a.pose, a.vel, a.bias, b.pose, b.vel, b.bias}, a.t_ns, imu[k].serial()});
      t.push_back({lidar[k].get(), &huber, 1.0, {a.pose, b.pose}, a.t_ns, lidar[k].serial()});
    }
    t.push_back({prior.get(), nullptr, 0.0, {nodes[0]->vel, nodes[0]->bias}, 0, prior.serial()});
    t.push_back({anchor.get(), nullptr, 0.0, {nodes[0]->pose}, 0, anchor.serial()});
    return t;
  }

  bool SameNodesAs(const Problem& o) const {
    for (int k = 0; k < kNodes; ++k) {
      if (std::memcmp(nodes[k]->pose, o.nodes[k]->pose, sizeof(nodes[k]->pose)) != 0) return false;
      if (std::memcmp(nodes[k]->vel, o.nodes[k]->vel, sizeof(nodes[k]->vel)) != 0) return false;
      if (std::memcmp(nodes[k]->bias, o.nodes[k]->bias, sizeof(nodes[k]->bias)) != 0) return false;
    }
    return true;
  }
};

/// Solves both problems, a with the cache (threshold 0), b without, and checks the summaries.
void SolveBoth(Problem* a, BlockSolver* sa, Problem* b, BlockSolver* sb, int* reused, int* linear) {
  BlockSolveOptions with, without;
  with.relinearize_threshold = 0.0;
  without.reuse_linearisations = false;
  ASSERT_TRUE(sa->Handles(a->w, a->Terms()));
  ASSERT_TRUE(sb->Handles(b->w, b->Terms()));
  const BlockSolveSummary ra = sa->Solve(a->Terms(), with);
  const BlockSolveSummary rb = sb->Solve(b->Terms(), without);
  ASSERT_TRUE(ra.usable);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(std::memcmp(&ra.final_cost, &rb.final_cost, sizeof(double)), 0);
  EXPECT_EQ(ra.pose_cov_tangent, rb.pose_cov_tangent);
  EXPECT_EQ(rb.work.terms_reused, 0);
  *reused += ra.work.terms_reused;
  *linear += ra.work.terms_linear_model;
}

TEST(BlockSolverCache, CachedAndThresholdZeroSolvesEqualUncachedBitForBit) {
  Problem a(false), b(false);
  BlockSolver sa, sb;
  int reused = 0, linear = 0;
  SolveBoth(&a, &sa, &b, &sb, &reused, &linear);
  ASSERT_TRUE(a.SameNodesAs(b));
  // The first pass of the next solve finds every term where the last solve left it.
  int reused_before = reused;
  SolveBoth(&a, &sa, &b, &sb, &reused, &linear);
  EXPECT_GE(reused - reused_before, static_cast<int>(a.Terms().size()));
  ASSERT_TRUE(a.SameNodesAs(b));
  // A new LiDAR measurement replaces a factor while no node has moved: the replaced term must be
  // evaluated (its new serial), not served from the old one's entry.
  for (Problem* p : {&a, &b}) {
    const Pose3 Ta = PoseFromBlock(p->nodes[1]->pose), Tb = PoseFromBlock(p->nodes[2]->pose);
    p->lidar[1] = MakeLidarFactor(Ta.Inverse() * Tb * ExpSE3((Vec6() << 0.01, 0, 0, 0.2, 0, 0).finished()),
                                  Mat6::Identity() * 1e-4);
  }
  SolveBoth(&a, &sa, &b, &sb, &reused, &linear);
  ASSERT_TRUE(a.SameNodesAs(b));
  // The IMU preintegration re-propagated in place (a moved bias): Changed() gives a new serial.
  for (Problem* p : {&a, &b}) {
    p->pre[2]->Repropagate(Vec3(0.02, 0, 0), Vec3(0, 0, 0.001));
    p->imu[2].Changed();
  }
  SolveBoth(&a, &sa, &b, &sb, &reused, &linear);
  ASSERT_TRUE(a.SameNodesAs(b));
  // A node moved by hand (a new node's guess): its terms are evaluated, the others reused.
  for (Problem* p : {&a, &b}) p->nodes[4]->vel[0] += 0.3;
  SolveBoth(&a, &sa, &b, &sb, &reused, &linear);
  ASSERT_TRUE(a.SameNodesAs(b));
  EXPECT_GT(reused, 0);
  EXPECT_EQ(linear, 0);  // threshold 0: no linear model, ever
}

// Negative control of the test above: the stale entry it guards against is real. A term whose
// cost function changed in place without a new serial is served from the cache (and gives a
// different cost than a fresh evaluation).
TEST(BlockSolverCache, UnchangedSerialServesTheStaleEntry) {
  Problem p(false);
  BlockSolver s;
  ASSERT_TRUE(s.Handles(p.w, p.Terms()));
  BlockSolveOptions o;
  double cost0 = 0.0, cost1 = 0.0, fresh = 0.0;
  std::vector<BlockSolver::Vec15> g;
  SolveWork work;
  ASSERT_TRUE(s.Linearize(p.Terms(), o, &cost0, &g, &work));
  p.pre[1]->Repropagate(Vec3(0.05, 0, 0), Vec3(0, 0, 0.002));  // no Changed()
  ASSERT_TRUE(s.Linearize(p.Terms(), o, &cost1, &g, &work));
  EXPECT_EQ(work.terms_evaluated, 0);
  EXPECT_EQ(cost1, cost0);
  BlockSolveOptions off;
  off.reuse_linearisations = false;
  ASSERT_TRUE(s.Linearize(p.Terms(), off, &fresh, &g, &work));
  EXPECT_NE(fresh, cost0);
}

/// The gradient and cost at the nodes' current values with threshold tau (the cache of s kept)
/// and freshly evaluated.
struct Compared {
  double cost_model = 0.0, cost_fresh = 0.0;
  double grad_err = 0.0, grad_norm = 0.0;
  SolveWork work;
};

Compared Compare(Problem* p, BlockSolver* s, double tau) {
  Compared c;
  BlockSolveOptions model, fresh;
  model.relinearize_threshold = tau;
  fresh.reuse_linearisations = false;
  std::vector<BlockSolver::Vec15> g_model, g_fresh;
  SolveWork fresh_work;
  BlockSolver other;
  EXPECT_TRUE(other.Handles(p->w, p->Terms()));
  EXPECT_TRUE(other.Linearize(p->Terms(), fresh, &c.cost_fresh, &g_fresh, &fresh_work));
  EXPECT_TRUE(s->Linearize(p->Terms(), model, &c.cost_model, &g_model, &c.work));
  for (int k = 0; k < kNodes; ++k) {
    c.grad_err = std::max(c.grad_err, (g_model[k] - g_fresh[k]).cwiseAbs().maxCoeff());
    c.grad_norm = std::max(c.grad_norm, g_fresh[k].cwiseAbs().maxCoeff());
  }
  return c;
}

/// Moves node k by eps in every tangent component (rotation about the right, PoseManifold::Plus).
void Move(Node* n, double eps) {
  PoseManifold m;
  double d[6], out[7];
  for (double& x : d) x = eps;
  m.Plus(n->pose, d, out);
  std::copy(out, out + 7, n->pose);
  for (double& x : n->vel) x += eps;
  for (double& x : n->bias) x += eps;
}

/// Handles p in s and takes the first pass with threshold tau: every term evaluated and cached, at
/// zero residuals (p consistent).
void FirstPass(Problem* p, BlockSolver* s, double tau) {
  ASSERT_TRUE(s->Handles(p->w, p->Terms()));
  BlockSolveOptions o;
  o.relinearize_threshold = tau;
  double cost0 = 0.0;
  std::vector<BlockSolver::Vec15> g0;
  SolveWork work;
  ASSERT_TRUE(s->Linearize(p->Terms(), o, &cost0, &g0, &work));
  EXPECT_EQ(work.terms_evaluated, static_cast<int>(p->Terms().size()));
  EXPECT_LT(cost0, 1e-12);
}

TEST(BlockSolverCache, LinearModelIsSecondOrderAndAMovedNodeIsRelinearised) {
  // Zero residuals at the linearisation point: there the Gauss-Newton model is the cost's own
  // second-order expansion, so its error is O(ε³) in the cost and O(ε²) in the gradient, against
  // O(ε²) and O(ε) for the cached values left unmoved.
  const double tau = 1e-3;
  double err_at[2] = {0.0, 0.0}, cost_err_at[2] = {0.0, 0.0};
  const double eps_at[2] = {4e-4, 1e-4};
  for (int i = 0; i < 2; ++i) {
    Problem p(true);
    BlockSolver s;
    ASSERT_NO_FATAL_FAILURE(FirstPass(&p, &s, tau));
    Move(p.nodes[2], eps_at[i]);
    Move(p.nodes[3], -eps_at[i]);
    const Compared c = Compare(&p, &s, tau);
    // The terms on nodes 2 and 3 (IMU 1-3, LiDAR 1-3) use their model, the rest are reused.
    EXPECT_EQ(c.work.terms_linear_model, 6);
    EXPECT_EQ(c.work.terms_evaluated, 0);
    EXPECT_GT(c.cost_fresh, 0.0);
    err_at[i] = c.grad_err / c.grad_norm;
    cost_err_at[i] = std::abs(c.cost_model - c.cost_fresh) / c.cost_fresh;
    std::printf("[linear model] eps %.0e: gradient rel. error %.2e, cost rel. error %.2e\n", eps_at[i], err_at[i],
                cost_err_at[i]);
    // Measured 1.6e-9 and 3.1e-12 at ε = 4e-4 (the unmoved cache: relative error 1 in both; a
    // left- instead of right-perturbed pose delta: ~|ω Δt| ≈ 0.06).
    EXPECT_LT(err_at[i], 1e-6) << eps_at[i];
    EXPECT_LT(cost_err_at[i], 1e-8) << eps_at[i];
  }
  // A quarter of the motion: the relative errors shrink by about four (first order in ε relative
  // to quantities that are themselves O(ε) and O(ε²)); at least by two.
  EXPECT_LT(err_at[1], 0.5 * err_at[0]);
  EXPECT_LT(cost_err_at[1], 0.5 * cost_err_at[0]);

  // Negative control: past the threshold the node's terms are evaluated, and the pass equals a
  // fresh one bit for bit.
  Problem p(true);
  BlockSolver s;
  ASSERT_NO_FATAL_FAILURE(FirstPass(&p, &s, tau));
  Move(p.nodes[2], 2 * tau);
  const Compared c = Compare(&p, &s, tau);
  EXPECT_EQ(c.work.terms_linear_model, 0);
  EXPECT_EQ(c.work.terms_evaluated, 4);  // IMU 1, 2 and LiDAR 1, 2
  EXPECT_EQ(std::memcmp(&c.cost_model, &c.cost_fresh, sizeof(double)), 0);
  EXPECT_EQ(c.grad_err, 0.0);
}

}  // namespace
}  // namespace roamer::estimation
