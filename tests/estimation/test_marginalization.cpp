// Marginalisation: the prior reproduces the information of the removed states.
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "imu_test_helpers.h"
#include "jacobian_check.h"
#include "roamer/estimation/imu_factor.h"
#include "roamer/estimation/lidar_relative_pose_factor.h"
#include "roamer/estimation/marginalization.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/pose_prior_factor.h"
#include "roamer/estimation/velocity_bias_prior_factor.h"

namespace roamer::estimation {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// r = Σ_k A_k x_k − z, Euclidean blocks of size 3.
class LinearFactor final : public ceres::CostFunction {
 public:
  LinearFactor(std::vector<MatrixXd> A, VectorXd z) : A_(std::move(A)), z_(std::move(z)) {
    set_num_residuals(static_cast<int>(z_.size()));
    for (const auto& a : A_) mutable_parameter_block_sizes()->push_back(static_cast<int>(a.cols()));
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    VectorXd res = -z_;
    for (size_t k = 0; k < A_.size(); ++k)
      res += A_[k] * Eigen::Map<const VectorXd>(x[k], A_[k].cols());
    Eigen::Map<VectorXd>{r, res.size()} = res;
    if (J) {
      for (size_t k = 0; k < A_.size(); ++k) {
        if (J[k]) Eigen::Map<RowMat>(J[k], A_[k].rows(), A_[k].cols()) = A_[k];
      }
    }
    return true;
  }
  const std::vector<MatrixXd>& A() const { return A_; }
  const VectorXd& z() const { return z_; }

 private:
  std::vector<MatrixXd> A_;
  VectorXd z_;
};

// A small linear Gaussian problem over blocks a, b (to drop) and c, d (kept).
struct LinearProblem {
  std::array<double, 3> a{}, b{}, c{}, d{};
  struct Spec {
    std::vector<int> blocks;  // 0 a, 1 b, 2 c, 3 d
    std::vector<MatrixXd> A;
    VectorXd z;
  };
  std::vector<Spec> specs;

  explicit LinearProblem(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0.0, 1.0);
    auto rnd = [&](int r, int c) {
      MatrixXd M(r, c);
      for (int i = 0; i < r; ++i)
        for (int j = 0; j < c; ++j) M(i, j) = N(rng);
      return M;
    };
    auto add = [&](std::vector<int> blocks, int rows) {
      Spec s;
      s.blocks = blocks;
      for (size_t k = 0; k < blocks.size(); ++k) s.A.push_back(rnd(rows, 3));
      s.z = rnd(rows, 1);
      specs.push_back(s);
    };
    add({0}, 3);     // prior on a
    add({0, 1}, 4);  // a-b
    add({1, 2}, 3);  // b-c
    add({0, 2}, 2);  // a-c
    add({2, 3}, 3);  // c-d (stays)
    add({3}, 2);     // on d (stays)
    for (auto* x : {&a, &b, &c, &d})
      for (double& v : *x) v = N(rng);
  }
  double* Block(int i) { return std::array<double*, 4>{a.data(), b.data(), c.data(), d.data()}[i]; }
  bool TouchesDropped(const Spec& s) const {
    for (int b : s.blocks)
      if (b < 2) return true;
    return false;
  }
  LinearFactor* Make(const Spec& s) const { return new LinearFactor(s.A, s.z); }
  std::vector<double*> Blocks(const Spec& s) {
    std::vector<double*> out;
    for (int b : s.blocks) out.push_back(Block(b));
    return out;
  }
  std::vector<int> DropIndices(const Spec& s) const {
    std::vector<int> out;
    for (size_t k = 0; k < s.blocks.size(); ++k)
      if (s.blocks[k] < 2) out.push_back(static_cast<int>(k));
    return out;
  }
  /// Every factor touching a or b, with a and b to drop (the marginalisation of both at once).
  void AddDroppedTerms(MarginalizationInfo* info) {
    for (const Spec& s : specs) {
      if (TouchesDropped(s)) info->AddResidualBlock(Make(s), nullptr, Blocks(s), DropIndices(s));
    }
  }
};

ceres::Solver::Options TightOptions() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = 1e-16;
  o.parameter_tolerance = 1e-16;
  o.max_num_iterations = 100;
  o.num_threads = 1;
  return o;
}

TEST(Marginalization, PriorEqualsDenseSchurComplement) {
  LinearProblem lp(7);
  // Dense system over [c, d, a, b] from the factors touching a or b, built directly from A, z.
  MatrixXd H = MatrixXd::Zero(12, 12);
  VectorXd g = VectorXd::Zero(12);
  const int pos[4] = {6, 9, 0, 3};  // a, b, c, d offsets in [c d a b]
  for (const auto& s : lp.specs) {
    if (!lp.TouchesDropped(s)) continue;
    MatrixXd J = MatrixXd::Zero(s.z.size(), 12);
    VectorXd r = -s.z;
    for (size_t k = 0; k < s.blocks.size(); ++k) {
      J.middleCols(pos[s.blocks[k]], 3) = s.A[k];
      r += s.A[k] * Eigen::Map<const Vec3>(lp.Block(s.blocks[k]));
    }
    H += J.transpose() * J;
    g += J.transpose() * r;
  }
  const MatrixXd Hmm_inv = H.bottomRightCorner(6, 6).inverse();
  const MatrixXd H_schur =
      H.topLeftCorner(6, 6) - H.topRightCorner(6, 6) * Hmm_inv * H.bottomLeftCorner(6, 6);
  const VectorXd g_schur = g.head(6) - H.topRightCorner(6, 6) * Hmm_inv * g.tail(6);

  MarginalizationInfo info;
  lp.AddDroppedTerms(&info);
  ASSERT_TRUE(info.Marginalize());
  ASSERT_EQ(info.KeptBlocks().size(), 1u);  // only c is connected to a, b; d is not in the prior
  EXPECT_EQ(info.KeptBlocks()[0], lp.c.data());
  const MatrixXd Hc = H_schur.topLeftCorner(3, 3);  // d has no entries: the prior is on c alone
  EXPECT_LT((info.information() - Hc).norm(), 1e-10 * Hc.norm());
  EXPECT_LT((info.gradient() - g_schur.head(3)).norm(), 1e-10 * (1.0 + g_schur.norm()));
  EXPECT_LT(H_schur.rightCols(3).norm(), 1e-12);
  EXPECT_EQ(info.rank(), 3);
  // The factor's residual at the linearisation point is r*, its Jacobian J*.
  MarginalizationFactor f(info);
  const double* p[1] = {lp.c.data()};
  VectorXd r(3);
  RowMat J(3, 3);
  double* jp[1] = {J.data()};
  ASSERT_TRUE(f.Evaluate(p, r.data(), jp));
  EXPECT_LT((r - info.linearized_residual()).norm(), 1e-12);
  EXPECT_LT((MatrixXd(J) - info.linearized_jacobian()).norm(), 1e-12);
}

// GIVEN the linear problem with two blocks a, b leaving
// WHEN both are marginalised in one elimination (the smoother's window move), or a first and then
//      b with the first prior as one of b's terms (one node at a time)
// THEN the two priors on c are the same information and gradient
TEST(Marginalization, TwoBlocksAtOnceEqualOneAfterAnother) {
  LinearProblem lp(13);
  MarginalizationInfo joint;
  lp.AddDroppedTerms(&joint);
  ASSERT_TRUE(joint.Marginalize());

  auto indices_of = [](const std::vector<double*>& blocks, const double* drop) {
    std::vector<int> out;
    for (size_t k = 0; k < blocks.size(); ++k)
      if (blocks[k] == drop) out.push_back(static_cast<int>(k));
    return out;
  };
  MarginalizationInfo first;  // drops a
  for (const auto& s : lp.specs) {
    const std::vector<double*> blocks = lp.Blocks(s);
    const std::vector<int> drop = indices_of(blocks, lp.a.data());
    if (!drop.empty()) first.AddResidualBlock(lp.Make(s), nullptr, blocks, drop);
  }
  ASSERT_TRUE(first.Marginalize());
  MarginalizationInfo second;  // then b: the first prior and b's remaining terms
  const std::vector<double*> prior_blocks = first.KeptBlocks();
  second.AddResidualBlock(new MarginalizationFactor(first), nullptr, prior_blocks,
                          indices_of(prior_blocks, lp.b.data()));
  for (const auto& s : lp.specs) {
    const std::vector<double*> blocks = lp.Blocks(s);
    if (!indices_of(blocks, lp.a.data()).empty()) continue;
    const std::vector<int> drop = indices_of(blocks, lp.b.data());
    if (!drop.empty()) second.AddResidualBlock(lp.Make(s), nullptr, blocks, drop);
  }
  ASSERT_TRUE(second.Marginalize());
  ASSERT_EQ(joint.KeptBlocks(), second.KeptBlocks());
  EXPECT_LT((joint.information() - second.information()).norm(),
            1e-10 * joint.information().norm());
  EXPECT_LT((joint.gradient() - second.gradient()).norm(), 1e-10 * (1.0 + joint.gradient().norm()));
  EXPECT_GT(joint.information().norm(), 0.0);
}

TEST(Marginalization, RandomWalkIsTheKalmanTimeUpdateOfTheBlock) {
  // GIVEN a prior on c (3-d), WHEN c random-walks with variance q (one axis 0), THEN the prior's
  // covariance is Σ + diag(q) and its mean is unchanged; bad requests leave the prior unchanged.
  LinearProblem lp(7);
  MarginalizationInfo info;
  lp.AddDroppedTerms(&info);
  EXPECT_FALSE(info.AddRandomWalk(lp.c.data(), Vec3(1.0, 1.0, 1.0)));  // before Marginalize()
  ASSERT_TRUE(info.Marginalize());
  const MatrixXd H0 = info.information();
  const VectorXd b0 = info.gradient();
  const MatrixXd cov0 = H0.inverse();
  const VectorXd mean0 = -H0.ldlt().solve(b0);  // the prior's minimum, about x̄
  const Vec3 q(0.3, 0.0, 2.0);
  ASSERT_TRUE(info.AddRandomWalk(lp.c.data(), q));
  const MatrixXd cov1 = info.information().inverse();
  const MatrixXd expected = cov0 + MatrixXd(q.asDiagonal());
  EXPECT_LT((cov1 - expected).norm(), 1e-10 * expected.norm()) << cov1 << "\n" << expected;
  const VectorXd mean1 = -info.information().ldlt().solve(info.gradient());
  EXPECT_LT((mean1 - mean0).norm(), 1e-10 * (1.0 + mean0.norm()));
  EXPECT_EQ(info.rank(), 3);
  // The factor built afterwards carries the updated prior.
  MarginalizationFactor f(info);
  const double* p[1] = {lp.c.data()};
  VectorXd r(3);
  RowMat J(3, 3);
  double* jp[1] = {J.data()};
  ASSERT_TRUE(f.Evaluate(p, r.data(), jp));
  EXPECT_LT((MatrixXd(J).transpose() * MatrixXd(J) - info.information()).norm(), 1e-10 * H0.norm());
  const MatrixXd H1 = info.information();
  EXPECT_FALSE(info.AddRandomWalk(lp.d.data(), Vec3(1.0, 1.0, 1.0)));  // d is not in the prior
  EXPECT_FALSE(info.AddRandomWalk(lp.c.data(), Vec3(-1.0, 1.0, 1.0)));
  EXPECT_FALSE(info.AddRandomWalk(lp.c.data(), Vec3(std::nan(""), 1.0, 1.0)));
  EXPECT_FALSE(info.AddRandomWalk(lp.c.data(), VectorXd::Ones(2)));
  EXPECT_EQ(info.information(), H1);
}

// Solves a problem and returns the blocks' values and joint covariance.
struct Solution {
  VectorXd x;
  MatrixXd cov;
};
Solution SolveAndCovariance(ceres::Problem* problem, const std::vector<double*>& blocks,
                            const std::vector<int>& tangent_sizes) {
  ceres::Solver::Summary summary;
  ceres::Solve(TightOptions(), problem, &summary);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (double* a : blocks)
    for (double* b : blocks) pairs.emplace_back(a, b);
  EXPECT_TRUE(cov.Compute(pairs, problem));
  int n = 0;
  std::vector<int> off;
  for (int t : tangent_sizes) {
    off.push_back(n);
    n += t;
  }
  Solution s;
  s.cov.setZero(n, n);
  s.x.setZero(0);
  for (size_t i = 0; i < blocks.size(); ++i) {
    for (size_t j = 0; j < blocks.size(); ++j) {
      RowMat c(tangent_sizes[i], tangent_sizes[j]);
      cov.GetCovarianceBlockInTangentSpace(blocks[i], blocks[j], c.data());
      s.cov.block(off[i], off[j], tangent_sizes[i], tangent_sizes[j]) = c;
    }
  }
  return s;
}

TEST(Marginalization, LinearPriorGivesFullProblemEstimateAndCovariance) {
  // GIVEN a linear Gaussian problem, WHEN a and b are marginalised at an arbitrary point, THEN
  // [prior + remaining factors] has the full problem's estimate and marginal covariance of c, d.
  LinearProblem full(11);
  ceres::Problem pf;
  for (const auto& s : full.specs) pf.AddResidualBlock(full.Make(s), nullptr, full.Blocks(s));
  const Solution sf = SolveAndCovariance(&pf, {full.c.data(), full.d.data()}, {3, 3});

  LinearProblem red(11);  // same factors and starting values
  MarginalizationInfo info;
  red.AddDroppedTerms(&info);
  ASSERT_TRUE(info.Marginalize());
  ceres::Problem pr;
  pr.AddResidualBlock(new MarginalizationFactor(info), nullptr, info.KeptBlocks());
  for (const auto& s : red.specs) {
    if (!red.TouchesDropped(s)) pr.AddResidualBlock(red.Make(s), nullptr, red.Blocks(s));
  }
  const Solution sr = SolveAndCovariance(&pr, {red.c.data(), red.d.data()}, {3, 3});
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(red.c[k], full.c[k], 1e-9);
    EXPECT_NEAR(red.d[k], full.d[k], 1e-9);
  }
  EXPECT_LT((sr.cov - sf.cov).norm(), 1e-9 * sf.cov.norm());
}

TEST(Marginalization, RobustLossIsAppliedAsCeresDoes) {
  // The prior from a Huber-wrapped factor in its outlier region equals the Schur complement of
  // the Jacobian Ceres itself reports for the robustified problem (Problem::Evaluate applies the
  // loss through its Corrector).
  LinearProblem lp(5);
  lp.specs[1].z *= 50.0;  // a-b factor far in Huber's linear region
  const double delta = 0.5;
  ceres::Problem p;
  for (const auto& s : lp.specs) {
    if (lp.TouchesDropped(s))
      p.AddResidualBlock(lp.Make(s), new ceres::HuberLoss(delta), lp.Blocks(s));
  }
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {lp.c.data(), lp.a.data(), lp.b.data()};
  ceres::CRSMatrix crs;
  std::vector<double> res;
  ASSERT_TRUE(p.Evaluate(eo, nullptr, &res, nullptr, &crs));
  MatrixXd J = MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  const MatrixXd H = J.transpose() * J;
  const MatrixXd Hs = H.topLeftCorner(3, 3) - H.topRightCorner(3, 6) *
                                                  H.bottomRightCorner(6, 6).inverse() *
                                                  H.bottomLeftCorner(6, 3);

  MarginalizationInfo info;
  for (const auto& s : lp.specs) {
    if (lp.TouchesDropped(s)) {
      info.AddResidualBlock(lp.Make(s), new ceres::HuberLoss(delta), lp.Blocks(s),
                            lp.DropIndices(s));
    }
  }
  ASSERT_TRUE(info.Marginalize());
  EXPECT_LT((info.information() - Hs).norm(), 1e-9 * Hs.norm());
  // ... and differs from the unrobustified prior (the loss did something).
  MarginalizationInfo plain;
  lp.AddDroppedTerms(&plain);
  ASSERT_TRUE(plain.Marginalize());
  EXPECT_GT((plain.information() - Hs).norm(), 1e-3 * Hs.norm());
}

TEST(Marginalization, RejectsBadInput) {
  LinearProblem lp(3);
  {
    MarginalizationInfo info;
    info.AddResidualBlock(lp.Make(lp.specs[4]), nullptr, lp.Blocks(lp.specs[4]), {});
    const Status s = info.Marginalize();
    EXPECT_FALSE(s);
    EXPECT_NE(s.reason.find("dropping"), std::string::npos);
  }
  {
    MarginalizationInfo info;
    info.AddResidualBlock(lp.Make(lp.specs[1]), nullptr, lp.Blocks(lp.specs[1]), {0, 2});
    EXPECT_FALSE(info.Marginalize());
  }
  {
    MarginalizationInfo info;
    info.AddResidualBlock(lp.Make(lp.specs[0]), nullptr, lp.Blocks(lp.specs[0]), {0});
    EXPECT_FALSE(info.Marginalize());  // nothing kept
  }
  {
    MarginalizationInfo info;
    info.AddResidualBlock(lp.Make(lp.specs[2]), nullptr, {lp.b.data()}, {0});  // 1 of 2 blocks
    EXPECT_FALSE(info.Marginalize());
  }
  {
    MarginalizationInfo info;
    lp.a[0] = NAN;
    info.AddResidualBlock(lp.Make(lp.specs[1]), nullptr, lp.Blocks(lp.specs[1]), {0});
    const Status s = info.Marginalize();
    EXPECT_FALSE(s);
    EXPECT_NE(s.reason.find("non-finite"), std::string::npos);
  }
}

// ------------------------------------------------------------- nonlinear: IMU + LiDAR chain

// Four nodes 0.1 s apart on the analytic trajectory, IMU factors between them, LiDAR relative
// poses with deterministic errors (so the optimum is not the truth), priors on node 0.
struct Chain {
  static constexpr int kNodes = 4;
  AnalyticTrajectory traj;
  Vec3 ba{0.03, -0.02, 0.05}, bg{0.004, -0.003, 0.002};
  std::array<std::array<double, 7>, kNodes> pose;
  std::array<std::array<double, 3>, kNodes> vel;
  std::array<std::array<double, 6>, kNodes> bias;
  std::vector<std::unique_ptr<ImuPreintegration>> pre;
  std::vector<Pose3> lidar;
  Mat6 lidar_cov = Mat6::Identity();

  Chain() {
    lidar_cov.diagonal() << 1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4;
    for (int i = 0; i < kNodes; ++i) {
      const double t = 0.1 * i;
      PoseToBlock({traj.R(t), traj.p(t)}, pose[i].data());
      Eigen::Map<Vec3>{vel[i].data()} = traj.v(t);
      Eigen::Map<Vec3>{bias[i].data()} = ba;
      Eigen::Map<Vec3>{bias[i].data() + 3} = bg;
      if (i + 1 < kNodes) {
        pre.push_back(std::make_unique<ImuPreintegration>(
            Preintegrate(traj, t, 0.1, 400.0, ba, bg, Vec3::Zero(), Vec3::Zero())));
        const Pose3 Ti{traj.R(t), traj.p(t)}, Tj{traj.R(t + 0.1), traj.p(t + 0.1)};
        Vec6 err;
        err << 0.002 * (i + 1), -0.001, 0.0015, 0.01, -0.02 * i, 0.015;
        lidar.push_back(Ti.Inverse() * Tj * ExpSE3(err));
      }
    }
  }
  ceres::CostFunction* Imu(int i) const { return new ImuFactor(pre[i].get(), kGravity); }
  ceres::CostFunction* Lidar(int i) const {
    return LidarRelativePoseFactor::Create(lidar[i], lidar_cov).value->release();
  }
  ceres::CostFunction* PosePrior() const {
    Mat6 cov = Mat6::Identity() * 1e-4;
    return PosePriorFactor::Create({traj.R(0), traj.p(0)}, cov).value->release();
  }
  ceres::CostFunction* VelBiasPrior() const {
    Eigen::Matrix<double, 9, 9> cov = Eigen::Matrix<double, 9, 9>::Identity() * 1e-2;
    cov.bottomRightCorner<3, 3>() = Mat3::Identity() * 1e-4;
    return VelocityBiasPriorFactor::Create(traj.v(0), Vec3::Zero(), Vec3::Zero(), cov)
        .value->release();
  }
  std::vector<double*> Node(int i) { return {pose[i].data(), vel[i].data(), bias[i].data()}; }
  void AddParameters(ceres::Problem* p, int first) {
    for (int i = first; i < kNodes; ++i) {
      p->AddParameterBlock(pose[i].data(), 7, new PoseManifold);
      p->AddParameterBlock(vel[i].data(), 3);
      p->AddParameterBlock(bias[i].data(), 6);
    }
  }
  void AddBetween(ceres::Problem* p, int i) {
    p->AddResidualBlock(Imu(i), nullptr,
                        {pose[i].data(), vel[i].data(), bias[i].data(), pose[i + 1].data(),
                         vel[i + 1].data(), bias[i + 1].data()});
    p->AddResidualBlock(Lidar(i), nullptr, pose[i].data(), pose[i + 1].data());
  }
  void BuildFull(ceres::Problem* p) {
    AddParameters(p, 0);
    p->AddResidualBlock(PosePrior(), nullptr, pose[0].data());
    p->AddResidualBlock(VelBiasPrior(), nullptr, vel[0].data(), bias[0].data());
    for (int i = 0; i + 1 < kNodes; ++i) AddBetween(p, i);
  }
  // Marginalises node 0 at the current values and builds [prior + factors of nodes 1..3].
  Status BuildReduced(ceres::Problem* p, MarginalizationInfo* info) {
    info->AddResidualBlock(PosePrior(), nullptr, {pose[0].data()}, {0});
    info->AddResidualBlock(VelBiasPrior(), nullptr, {vel[0].data(), bias[0].data()}, {0, 1});
    info->AddResidualBlock(Imu(0), nullptr,
                           {pose[0].data(), vel[0].data(), bias[0].data(), pose[1].data(),
                            vel[1].data(), bias[1].data()},
                           {0, 1, 2});
    info->AddResidualBlock(Lidar(0), nullptr, {pose[0].data(), pose[1].data()}, {0});
    if (Status s = info->Marginalize(); !s) return s;
    AddParameters(p, 1);
    p->AddResidualBlock(new MarginalizationFactor(*info), nullptr, info->KeptBlocks());
    for (int i = 1; i + 1 < kNodes; ++i) AddBetween(p, i);
    return Status::Ok();
  }
  VectorXd Stack(int first) const {
    VectorXd x(16 * (kNodes - first));
    for (int i = first; i < kNodes; ++i) {
      x.segment(16 * (i - first), 16)
          << Eigen::Map<const Eigen::Matrix<double, 7, 1>>(pose[i].data()),
          Eigen::Map<const Vec3>(vel[i].data()), Eigen::Map<const Vec6>(bias[i].data());
    }
    return x;
  }
  void Perturb(int i, double scale) {
    const double d[6] = {0.01 * scale,  -0.02 * scale,  0.015 * scale,
                         0.005 * scale, -0.004 * scale, 0.003 * scale};
    std::array<double, 7> out;
    PoseManifold().Plus(pose[i].data(), d, out.data());
    pose[i] = out;
    vel[i][0] += 0.02 * scale;
    vel[i][2] -= 0.01 * scale;
  }
};

TEST(Marginalization, FactorJacobianMatchesNumericThroughManifold) {
  Chain ch;
  ch.Perturb(0, 1.0);
  MarginalizationInfo info;
  ceres::Problem p;
  ASSERT_TRUE(ch.BuildReduced(&p, &info));
  MarginalizationFactor f(info);
  ch.Perturb(1, 3.0);  // evaluate away from x̄ so J_r⁻¹(Log(q̄⁻¹q)) ≠ I
  PoseManifold pm;
  std::vector<std::vector<double>> x;
  std::vector<const ceres::Manifold*> m;
  for (double* b : info.KeptBlocks()) {
    const int size = b == ch.pose[1].data() ? 7 : (b == ch.vel[1].data() ? 3 : 6);
    x.emplace_back(b, b + size);
    m.push_back(size == 7 ? &pm : nullptr);
  }
  std::string log;
  EXPECT_TRUE(testing::CheckJacobians(f, m, x, 1e-6, &log)) << log;
}

TEST(Marginalization, NonlinearChainPriorReproducesFullSmoother) {
  // GIVEN the full problem solved, WHEN node 0 is marginalised at the optimum and the reduced
  // problem is re-solved from a perturbed start, THEN it returns to the same estimate and the
  // same marginal covariance of the newest node (linearised at the optimum the prior's
  // gradient and Hessian are exact there; only the solver tolerance remains).
  Chain full;
  ceres::Problem pf;
  full.BuildFull(&pf);
  const Solution sf = SolveAndCovariance(&pf, {full.pose[3].data(), full.vel[3].data()}, {6, 3});

  Chain red;
  red.pose = full.pose;
  red.vel = full.vel;
  red.bias = full.bias;
  MarginalizationInfo info;
  ceres::Problem pr;
  ASSERT_TRUE(red.BuildReduced(&pr, &info));
  EXPECT_EQ(info.rank(), 15);
  red.Perturb(2, 1.0);
  red.Perturb(3, 1.0);
  const Solution sr = SolveAndCovariance(&pr, {red.pose[3].data(), red.vel[3].data()}, {6, 3});
  const VectorXd dx = red.Stack(1) - full.Stack(1);
  EXPECT_LT(dx.lpNorm<Eigen::Infinity>(), 1e-7) << dx.transpose();
  std::printf("prior at the optimum: max |x_reduced - x_full| %.2e, cov rel. diff %.2e\n",
              dx.lpNorm<Eigen::Infinity>(), (sr.cov - sf.cov).norm() / sf.cov.norm());
  EXPECT_LT((sr.cov - sf.cov).norm(), 1e-5 * sf.cov.norm());

  // Marginalised at a point 1–2 cm / 5 mrad off the optimum, the prior is linearised in the
  // wrong place: the estimate moves, but only slightly (measured and bounded here).
  Chain off;
  off.pose = full.pose;
  off.vel = full.vel;
  off.bias = full.bias;
  off.Perturb(0, 1.0);
  off.Perturb(1, 1.0);
  MarginalizationInfo info2;
  ceres::Problem po;
  ASSERT_TRUE(off.BuildReduced(&po, &info2));
  const Solution so = SolveAndCovariance(&po, {off.pose[3].data(), off.vel[3].data()}, {6, 3});
  const Vec6 dpose = PoseMinus(off.pose[3].data(), full.pose[3].data());
  const double dv =
      (Eigen::Map<const Vec3>(off.vel[3].data()) - Eigen::Map<const Vec3>(full.vel[3].data()))
          .norm();
  std::printf(
      "prior linearised off-optimum: newest node |dp| %.2e m |dθ| %.2e rad |dv| %.2e m/s, "
      "cov rel. diff %.2e\n",
      dpose.segment<3>(kPosePos).norm(), dpose.segment<3>(kPoseRot).norm(), dv, (so.cov - sf.cov).norm() / sf.cov.norm());
  EXPECT_LT(dpose.segment<3>(kPosePos).norm(), 2e-3);
  EXPECT_LT(dpose.segment<3>(kPoseRot).norm(), 1e-3);
  EXPECT_LT(dv, 1e-2);
  EXPECT_LT((so.cov - sf.cov).norm(), 0.1 * sf.cov.norm());
}

}  // namespace
}  // namespace roamer::estimation
