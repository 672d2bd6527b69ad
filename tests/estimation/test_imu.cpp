// Pose manifold, IMU preintegration and IMU factor.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "imu_test_helpers.h"
#include "jacobian_check.h"
#include "roamer/estimation/imu_factor.h"
#include "roamer/estimation/imu_preintegration.h"
#include "roamer/estimation/pose_manifold.h"

namespace roamer::estimation {
namespace {

using testing::CheckJacobians;
using testing::CorruptedJacobian;

// ---------------------------------------------------------------- PoseManifold

TEST(PoseManifold, PlusMinusRoundTripAndTrickJacobians) {
  PoseManifold m;
  double x[7];
  PoseToBlock({FromRollPitchYaw(0.3, -0.2, 1.0), Vec3(1, 2, 3)}, x);
  const double delta[6] = {0.1, -0.2, 0.3, 0.05, -0.02, 0.04};
  double y[7], back[6];
  ASSERT_TRUE(m.Plus(x, delta, y));
  ASSERT_TRUE(m.Minus(y, x, back));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(back[i], delta[i], 1e-12);
  // The tangent is [δθ; δp]: Plus is R Exp(δθ) (body), p + δp (world).
  const Pose3 X = PoseFromBlock(x), Y = PoseFromBlock(y);
  EXPECT_LT((Y.R - X.R * ExpSO3(Vec3(0.1, -0.2, 0.3))).norm(), 1e-12);
  EXPECT_LT((Y.p - X.p - Vec3(0.05, -0.02, 0.04)).norm(), 1e-12);
  static_assert(kPoseRot == 0 && kPosePos == 3, "one tangent order: rotation, then translation");
  EXPECT_NEAR(Eigen::Map<const Quat>(y + 3).norm(), 1.0, 1e-14);

  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> M;
  ASSERT_TRUE(m.PlusJacobian(x, P.data()));
  ASSERT_TRUE(m.MinusJacobian(x, M.data()));
  Eigen::Matrix<double, 7, 6> P_expected = Eigen::Matrix<double, 7, 6>::Zero();
  P_expected.topRows<6>().setIdentity();
  EXPECT_EQ(P, P_expected);
  EXPECT_EQ(M * P, Mat6::Identity());
}

// ---------------------------------------------------------------- Preintegration

TEST(ImuPreintegration, MatchesAnalyticTrajectory) {
  // GIVEN a known trajectory sampled noise-free at 400 Hz for 1 s, WHEN preintegrated, THEN ΔR is
  // exact (constant rate) and Δv, Δp are within the Euler (left Riemann sum) error bound
  // ½·Δt·T·max|ȧ_w| (and ½·Δt·T²·max|ȧ_w| for Δp), and the error halves at 800 Hz.
  const AnalyticTrajectory traj;
  const double t0 = 0.37, T = 1.0;
  const TruthDeltas truth = Truth(traj, t0, T);
  const double max_jerk = traj.A_mps2.norm() * traj.w();
  double err_v[2], err_p[2];
  for (int i = 0; i < 2; ++i) {
    const double rate = 400.0 * (i + 1);
    const ImuPreintegration pre =
        Preintegrate(traj, t0, T, rate, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
    const double dt = 1.0 / rate;
    EXPECT_NEAR(pre.dt_s(), T, 1e-12);
    EXPECT_LT(LogSO3(truth.dR.transpose() * pre.dR()).norm(), 1e-10);
    err_v[i] = (pre.dv() - truth.dv).norm();
    err_p[i] = (pre.dp() - truth.dp).norm();
    EXPECT_LT(err_v[i], 0.5 * dt * T * max_jerk) << "rate " << rate;
    EXPECT_LT(err_p[i], 0.5 * dt * T * T * max_jerk) << "rate " << rate;
  }
  EXPECT_NEAR(err_v[1] / err_v[0], 0.5, 0.05);  // first-order convergence: the scheme is Euler
  EXPECT_NEAR(err_p[1] / err_p[0], 0.5, 0.05);
  EXPECT_GT(err_v[0], 0.0);
  std::printf("preintegration error at 400 Hz over 1 s: |dv| %.3e m/s, |dp| %.3e m\n", err_v[0],
              err_p[0]);
}

TEST(ImuPreintegration, RemovesLinearisationBias) {
  // Samples carrying biases, integrated at those biases, give the bias-free truth.
  const AnalyticTrajectory traj;
  const Vec3 ba(0.05, -0.03, 0.08), bg(0.01, 0.02, -0.015);
  const ImuPreintegration pre = Preintegrate(traj, 0.0, 0.5, 400.0, ba, bg, ba, bg);
  const ImuPreintegration ref =
      Preintegrate(traj, 0.0, 0.5, 400.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  EXPECT_LT(LogSO3(ref.dR().transpose() * pre.dR()).norm(), 1e-12);
  EXPECT_LT((ref.dv() - pre.dv()).norm(), 1e-11);
  EXPECT_LT((ref.dp() - pre.dp()).norm(), 1e-11);
}

TEST(ImuPreintegration, BiasJacobiansMatchFiniteDifferencesOfRepropagate) {
  const AnalyticTrajectory traj;
  const Vec3 b0_a(0.02, -0.01, 0.03), b0_g(0.003, -0.002, 0.001);
  const ImuPreintegration pre =
      Preintegrate(traj, 0.2, 0.8, 400.0, Vec3::Zero(), Vec3::Zero(), b0_a, b0_g);
  const double h = 1e-5;
  for (int k = 0; k < 6; ++k) {
    Vec3 da = Vec3::Zero(), dg = Vec3::Zero();
    (k < 3 ? da[k] : dg[k - 3]) = h;
    ImuPreintegration plus = pre, minus = pre;
    plus.Repropagate(b0_a + da, b0_g + dg);
    minus.Repropagate(b0_a - da, b0_g - dg);
    const Vec3 num_R = LogSO3(minus.dR().transpose() * plus.dR()) / (2 * h);
    const Vec3 num_v = (plus.dv() - minus.dv()) / (2 * h);
    const Vec3 num_p = (plus.dp() - minus.dp()) / (2 * h);
    const Vec3 ana_R = k < 3 ? Vec3::Zero() : Vec3(pre.dR_dbg().col(k - 3));
    const Vec3 ana_v = k < 3 ? pre.dv_dba().col(k) : pre.dv_dbg().col(k - 3);
    const Vec3 ana_p = k < 3 ? pre.dp_dba().col(k) : pre.dp_dbg().col(k - 3);
    EXPECT_LT((num_R - ana_R).norm(), 1e-6 * (1.0 + ana_R.norm())) << "bias " << k;
    EXPECT_LT((num_v - ana_v).norm(), 1e-6 * (1.0 + ana_v.norm())) << "bias " << k;
    EXPECT_LT((num_p - ana_p).norm(), 1e-6 * (1.0 + ana_p.norm())) << "bias " << k;
  }
  // The first-order correction tracks a re-integration to second order in δb.
  const Vec3 dba(0.01, 0.02, -0.01), dbg(0.002, -0.003, 0.001);
  ImuPreintegration re = pre;
  re.Repropagate(b0_a + dba, b0_g + dbg);
  EXPECT_LT(LogSO3(re.dR().transpose() * pre.CorrectedDeltaR(b0_g + dbg)).norm(), 1e-5);
  EXPECT_LT((re.dv() - pre.CorrectedDeltaV(b0_a + dba, b0_g + dbg)).norm(), 1e-4);
  EXPECT_LT((re.dp() - pre.CorrectedDeltaP(b0_a + dba, b0_g + dbg)).norm(), 1e-4);
  EXPECT_GT((re.dv() - pre.dv()).norm(), 1e-3);  // ... and the correction was not negligible
  EXPECT_TRUE(pre.ShouldRepropagate(b0_a + dba, b0_g, 0.01, 0.01));
  EXPECT_FALSE(pre.ShouldRepropagate(b0_a, b0_g + dbg, 0.01, 0.01));
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  // GIVEN the discrete noise model (white gyro/accel noise of density σ, variance σ²/Δt per
  // sample), WHEN 2000 noisy preintegrations over 0.5 s are compared with the noise-free one,
  // THEN the sample covariance of [δφ, δv, δp] matches Forster's propagated covariance:
  // each variance within 15 % (standard error √(2/N) = 3.2 %), the mean Mahalanobis
  // distance near 9 (its standard error is √(18/N) = 0.09).
  const AnalyticTrajectory traj;
  ImuNoiseParams noise;
  noise.gyro_noise_density *= 20.0;  // make the rotation-velocity coupling visible
  noise.accel_noise_density *= 20.0;
  noise.integration_noise_density = 0.0;
  const double T = 0.5, rate = 400.0, dt = 1.0 / rate;
  const int n = static_cast<int>(T * rate);
  const ImuPreintegration ref = Preintegrate(traj, 0.0, T, rate, Vec3::Zero(), Vec3::Zero(),
                                             Vec3::Zero(), Vec3::Zero(), noise);
  std::mt19937 rng(42);
  std::normal_distribution<double> N01(0.0, 1.0);
  const double sg = noise.gyro_noise_density / std::sqrt(dt);
  const double sa = noise.accel_noise_density / std::sqrt(dt);
  const int runs = 2000;
  Mat9 S = Mat9::Zero();
  std::vector<Eigen::Matrix<double, 9, 1>> errs;
  for (int r = 0; r < runs; ++r) {
    ImuPreintegration pre(Vec3::Zero(), Vec3::Zero(), noise);
    for (int k = 0; k < n; ++k) {
      const double t = k * dt;
      const Vec3 eg(N01(rng), N01(rng), N01(rng)), ea(N01(rng), N01(rng), N01(rng));
      pre.Integrate(traj.specific_force(t) + sa * ea, traj.omega_radps + sg * eg, dt);
    }
    Eigen::Matrix<double, 9, 1> e;
    e << LogSO3(ref.dR().transpose() * pre.dR()), pre.dv() - ref.dv(), pre.dp() - ref.dp();
    errs.push_back(e);
    S += e * e.transpose();
  }
  S /= runs;
  const Mat9& P = ref.covariance();
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(S(i, i) / P(i, i), 1.0, 0.15) << "component " << i;
  }
  const Mat9 P_inv = P.inverse();
  double maha = 0.0;
  for (const auto& e : errs) maha += e.dot(P_inv * e);
  maha /= runs;
  EXPECT_NEAR(maha, 9.0, 0.4);
  // The rotation→velocity coupling (A's −ΔR ã^ Δt block) is present and predicted.
  const double corr_pred = P(0, 4) / std::sqrt(P(0, 0) * P(4, 4));
  const double corr_mc = S(0, 4) / std::sqrt(S(0, 0) * S(4, 4));
  EXPECT_NEAR(corr_mc, corr_pred, 0.1);
  std::printf("MC covariance: mean Mahalanobis %.3f (expect 9), corr(φx,vy) pred %.3f mc %.3f\n",
              maha, corr_pred, corr_mc);
}

TEST(ImuPreintegration, RejectsBadSamplesAndValidatesParams) {
  ImuPreintegration pre(Vec3::Zero(), Vec3::Zero(), Noise());
  pre.Integrate(Vec3(0, 0, kGravity), Vec3::Zero(), 0.0);
  pre.Integrate(Vec3(0, 0, kGravity), Vec3::Zero(), -0.1);
  pre.Integrate(Vec3(NAN, 0, kGravity), Vec3::Zero(), 0.0025);
  EXPECT_EQ(pre.rejected_samples(), 3);
  EXPECT_EQ(pre.samples().size(), 0u);
  EXPECT_TRUE(pre.sqrt_information().allFinite());
  pre.Integrate(Vec3(0, 0, kGravity), Vec3::Zero(), 0.0025);
  EXPECT_EQ(pre.samples().size(), 1u);
  EXPECT_TRUE(pre.sqrt_information().allFinite());  // one sample: still invertible (σ_int)
  EXPECT_TRUE(Noise().Validate());
  ImuNoiseParams bad;
  bad.gyro_noise_density = -1.0;
  const Status s = bad.Validate();
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("gyro_noise_density"), std::string::npos);
}

// GIVEN the same noisy samples, one bad among them
// WHEN integrated one by one, as one batch, and deltas-only
// THEN the batch equals the one-by-one accumulator (the square-root information formed once at
// the end is the one-by-one's last), and the deltas-only one has the same deltas and covariance
TEST(ImuPreintegration, BatchAndDeltasOnlyEqualOneByOne) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuIntegrationSample> samples;
  for (int k = 0; k < 40; ++k) {
    samples.push_back({Vec3(n(rng), n(rng), kGravity + n(rng)), Vec3(n(rng), n(rng), n(rng)) * 0.3,
                       0.0025 * (1.0 + 0.1 * n(rng))});
  }
  samples[17].dt_s = 0.0;  // rejected by all three
  const Vec3 ba(0.02, -0.01, 0.03), bg(0.001, 0.002, -0.001);
  ImuPreintegration one(ba, bg, Noise()), batch(ba, bg, Noise());
  ImuPreintegration deltas(ba, bg, Noise(), ImuPreintegration::Keep::kDeltasOnly);
  for (const ImuIntegrationSample& s : samples) {
    one.Integrate(s.accel_mps2, s.gyro_radps, s.dt_s);
    deltas.Integrate(s.accel_mps2, s.gyro_radps, s.dt_s);
  }
  batch.Integrate(samples);
  EXPECT_EQ(batch.rejected_samples(), 1);
  EXPECT_EQ(batch.samples().size(), one.samples().size());
  EXPECT_TRUE(deltas.samples().empty());
  EXPECT_EQ((batch.sqrt_information() - one.sqrt_information()).cwiseAbs().maxCoeff(), 0.0);
  for (const ImuPreintegration* p : {&batch, &deltas}) {
    EXPECT_EQ(p->dt_s(), one.dt_s());
    EXPECT_EQ((p->dR() - one.dR()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((p->dv() - one.dv()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((p->dp() - one.dp()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((p->covariance() - one.covariance()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((p->dv_dbg() - one.dv_dbg()).cwiseAbs().maxCoeff(), 0.0);
  }
}

// ---------------------------------------------------------------- ImuFactor

struct NodeState {
  double pose[7];
  double vel[3];
  double bias[6];
};
NodeState StateAt(const AnalyticTrajectory& traj, double t, const Vec3& ba, const Vec3& bg) {
  NodeState s;
  PoseToBlock({traj.R(t), traj.p(t)}, s.pose);
  Eigen::Map<Vec3>{s.vel} = traj.v(t);
  Eigen::Map<Vec3>{s.bias} = ba;
  Eigen::Map<Vec3>{s.bias + 3} = bg;
  return s;
}

Eigen::Matrix<double, 15, 1> Residual(const ImuFactor& f, const NodeState& i, const NodeState& j) {
  const double* params[6] = {i.pose, i.vel, i.bias, j.pose, j.vel, j.bias};
  Eigen::Matrix<double, 15, 1> r;
  EXPECT_TRUE(f.Evaluate(params, r.data(), nullptr));
  return r;
}
// Unweighted residual: S⁻¹ r.
Eigen::Matrix<double, 15, 1> Unweighted(const ImuPreintegration& pre,
                                        const Eigen::Matrix<double, 15, 1>& r) {
  return pre.sqrt_information().triangularView<Eigen::Lower>().solve(r);
}

std::vector<std::vector<double>> Blocks(const NodeState& i, const NodeState& j) {
  return {{i.pose, i.pose + 7}, {i.vel, i.vel + 3}, {i.bias, i.bias + 6},
          {j.pose, j.pose + 7}, {j.vel, j.vel + 3}, {j.bias, j.bias + 6}};
}

TEST(ImuFactor, ZeroResidualAtTruth) {
  const AnalyticTrajectory traj;
  const Vec3 ba(0.05, -0.03, 0.08), bg(0.01, 0.02, -0.015);
  const double t0 = 0.3, T = 0.25;
  const ImuPreintegration pre = Preintegrate(traj, t0, T, 400.0, ba, bg, ba, bg);
  const ImuFactor f(&pre, kGravity);
  const auto u =
      Unweighted(pre, Residual(f, StateAt(traj, t0, ba, bg), StateAt(traj, t0 + T, ba, bg)));
  // Only the Euler discretisation error remains (bounds as in MatchesAnalyticTrajectory).
  const double max_jerk = traj.A_mps2.norm() * traj.w();
  EXPECT_LT(u.segment<3>(0).norm(), 1e-10);
  EXPECT_LT(u.segment<3>(3).norm(), 0.5 * (1.0 / 400.0) * T * max_jerk);
  EXPECT_LT(u.segment<3>(6).norm(), 0.5 * (1.0 / 400.0) * T * T * max_jerk);
  EXPECT_LT(u.tail<6>().norm(), 1e-15);
}

TEST(ImuFactor, JacobiansMatchNumericThroughManifold) {
  const AnalyticTrajectory traj;
  const Vec3 ba(0.05, -0.03, 0.08), bg(0.01, 0.02, -0.015);
  const ImuPreintegration pre = Preintegrate(traj, 0.3, 0.25, 400.0, ba, bg, ba, bg);
  const ImuFactor f(&pre, kGravity);
  // Away from truth and from the linearisation biases, so every term is exercised.
  NodeState i = StateAt(traj, 0.3, ba + Vec3(0.02, -0.01, 0.03), bg + Vec3(0.004, -0.003, 0.005));
  NodeState j = StateAt(traj, 0.55, ba - Vec3(0.01, 0.02, 0.0), bg + Vec3(0.001, 0.002, -0.001));
  PoseManifold pm;
  const double dpose[6] = {0.05, -0.1, 0.08, 0.03, -0.04, 0.06};
  double tmp[7];
  pm.Plus(j.pose, dpose, tmp);
  std::copy(tmp, tmp + 7, j.pose);
  i.vel[0] += 0.2;
  const std::vector<const ceres::Manifold*> manifolds = {&pm, nullptr, nullptr,
                                                         &pm, nullptr, nullptr};
  std::string log;
  double max_err = 0.0;
  EXPECT_TRUE(CheckJacobians(f, manifolds, Blocks(i, j), 1e-6, &log, &max_err)) << log;
  std::printf("ImuFactor max relative Jacobian error %.2e\n", max_err);
  // A deliberately wrong entry (∂r_Δv/∂θ_i, 1 % of the column's scale) must fail the check.
  const CorruptedJacobian bad(&f, 0, 4, kPoseRot, 1e-2 * pre.sqrt_information()(4, 4));
  EXPECT_FALSE(CheckJacobians(bad, manifolds, Blocks(i, j), 1e-6));
}

TEST(ImuFactor, EffectOfBiases) {
  const AnalyticTrajectory traj;
  const Vec3 ba(0.05, -0.03, 0.08), bg(0.01, 0.02, -0.015);
  const double t0 = 0.3, T = 0.25;
  const ImuPreintegration pre = Preintegrate(traj, t0, T, 400.0, ba, bg, ba, bg);
  const ImuFactor f(&pre, kGravity);
  const NodeState si = StateAt(traj, t0, ba, bg), sj = StateAt(traj, t0 + T, ba, bg);
  const auto u0 = Unweighted(pre, Residual(f, si, sj));

  // An accelerometer bias error δ at node i shifts r_Δv by −∂Δv/∂b_a δ ≈ ΔR δ Δt (≈ δ·Δt) and
  // r_Δp by ≈ ½ δ Δt², and the random-walk residual by −δ.
  const Vec3 dba(0.1, -0.05, 0.02);
  NodeState a = si;
  Eigen::Map<Vec3>{a.bias} += dba;
  const auto ua = Unweighted(pre, Residual(f, a, sj));
  EXPECT_LT((ua.segment<3>(3) - u0.segment<3>(3) + pre.dv_dba() * dba).norm(), 1e-12);
  EXPECT_LT((ua.segment<3>(3) - u0.segment<3>(3) - dba * T).norm(), 0.1 * dba.norm() * T);
  EXPECT_LT((ua.segment<3>(6) - u0.segment<3>(6) - 0.5 * dba * T * T).norm(),
            0.1 * dba.norm() * T * T);
  EXPECT_LT((ua.segment<3>(9) - u0.segment<3>(9) + dba).norm(), 1e-12);

  // A gyro bias error δ at node i rotates the prediction: r_ΔR ≈ −∂ΔR/∂b_g δ ≈ δ·Δt; and the
  // factor with the first-order correction agrees with a re-integrated preintegration.
  const Vec3 dbg(0.01, -0.02, 0.015);
  NodeState g = si;
  Eigen::Map<Vec3>{g.bias + 3} += dbg;
  const auto ug = Unweighted(pre, Residual(f, g, sj));
  EXPECT_LT((ug.segment<3>(0) - dbg * T).norm(), 0.1 * dbg.norm() * T);
  ImuPreintegration re = pre;
  re.Repropagate(ba, bg + dbg);
  const ImuFactor f_re(&re, kGravity);
  const auto ug_re = Unweighted(re, Residual(f_re, g, sj));
  EXPECT_LT((ug.head<9>() - ug_re.head<9>()).norm(), 0.02 * (ug.head<9>() - u0.head<9>()).norm());

  // The random-walk weight is 1/(σ_b √Δt).
  const double expect_w = 1.0 / (Noise().accel_random_walk * std::sqrt(T));
  EXPECT_NEAR(pre.sqrt_information()(9, 9), expect_w, 1e-9 * expect_w);
}

}  // namespace
}  // namespace roamer::estimation
