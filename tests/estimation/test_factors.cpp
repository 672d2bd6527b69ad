// LiDAR relative-pose, radar velocity, prior and zero-velocity factors.
#include <gtest/gtest.h>

#include <cmath>

#include "imu_test_helpers.h"
#include "jacobian_check.h"
#include "roamer/core/radar_geometry.h"
#include "roamer/estimation/lidar_relative_pose_factor.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/pose_prior_factor.h"
#include "roamer/estimation/radar_velocity_factors.h"
#include "roamer/estimation/velocity_bias_prior_factor.h"
#include "roamer/estimation/zero_velocity_factor.h"

namespace roamer::estimation {
namespace {

using testing::CheckJacobians;
using testing::CorruptedJacobian;

std::vector<double> PoseVec(const Pose3& T) {
  std::vector<double> x(7);
  PoseToBlock(T, x.data());
  return x;
}

Mat6 SpdCovariance6() {
  Mat6 A;
  A << 2, 1, 0, 0, 0, 0.5, 1, 3, 0.2, 0, 0, 0, 0, 0.2, 1, 0.1, 0, 0, 0, 0, 0.1, 2, 0.3, 0, 0, 0, 0,
      0.3, 1.5, 0, 0.5, 0, 0, 0, 0, 1;
  return 1e-4 * A * A.transpose();
}

// ---------------------------------------------------------------- SE(3) Jacobian

TEST(Se3Jacobian, RightJacobianInverseMatchesFiniteDifferences) {
  for (const double scale : {1e-5, 0.3, 1.5}) {
    Vec6 xi;
    xi << 0.4, -0.3, 0.5, 1.0, -2.0, 0.7;
    xi.head<3>() *= scale;
    const Mat6 Jinv = RightJacobianInverseSE3(xi);
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      Vec6 d = Vec6::Zero();
      d[k] = h;
      const Vec6 num = (LogSE3(ExpSE3(xi) * ExpSE3(d)) - LogSE3(ExpSE3(xi) * ExpSE3(-d))) / (2 * h);
      EXPECT_LT((num - Jinv.col(k)).norm(), 1e-7) << "scale " << scale << " col " << k;
    }
  }
}

// ---------------------------------------------------------------- LiDAR relative pose

TEST(LidarRelativePoseFactor, ZeroResidualAtTruth) {
  const Pose3 Ti{FromRollPitchYaw(0.1, -0.2, 0.8), Vec3(10, -3, 1)};
  const Pose3 T_rel{FromRollPitchYaw(0.02, 0.01, 0.15), Vec3(1.2, 0.1, -0.05)};
  const Pose3 Tj = Ti * T_rel;
  auto f = LidarRelativePoseFactor::Create(T_rel, SpdCovariance6());
  ASSERT_TRUE(f) << f.reason;
  const auto xi = PoseVec(Ti), xj = PoseVec(Tj);
  const double* params[2] = {xi.data(), xj.data()};
  Vec6 r;
  ASSERT_TRUE((*f)->Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
}

TEST(LidarRelativePoseFactor, JacobiansMatchNumericThroughManifold) {
  const Pose3 Ti{FromRollPitchYaw(0.1, -0.2, 0.8), Vec3(10, -3, 1)};
  const Pose3 T_rel{FromRollPitchYaw(0.02, 0.01, 0.15), Vec3(1.2, 0.1, -0.05)};
  // Far from the measurement (residual rotation ~0.5 rad) so J_r⁻¹ ≠ I matters.
  const Pose3 Tj = Ti * T_rel * Pose3{FromRollPitchYaw(0.3, -0.2, 0.35), Vec3(0.5, -0.4, 0.3)};
  auto f = LidarRelativePoseFactor::Create(T_rel, SpdCovariance6());
  ASSERT_TRUE(f);
  PoseManifold pm;
  const std::vector<const ceres::Manifold*> m = {&pm, &pm};
  std::string log;
  double err = 0;
  EXPECT_TRUE(CheckJacobians(**f, m, {PoseVec(Ti), PoseVec(Tj)}, 1e-6, &log, &err)) << log;
  std::printf("LidarRelativePoseFactor max relative Jacobian error %.2e\n", err);
  const CorruptedJacobian bad(f->get(), 1, 3, 0, 1e-2 * (*f)->sqrt_information().norm());
  EXPECT_FALSE(CheckJacobians(bad, m, {PoseVec(Ti), PoseVec(Tj)}, 1e-6));
}

TEST(LidarRelativePoseFactor, EffectOfMeasurementAndCovariance) {
  // A translation error δ along the previous IMU x-axis gives r_trans = δ; the weight is 1/σ.
  const Pose3 Ti{FromRollPitchYaw(0.0, 0.0, 0.5), Vec3(1, 2, 0)};
  const Pose3 T_rel{Mat3::Identity(), Vec3(1.0, 0, 0)};
  const double sigma_t = 0.02, sigma_r = 0.005;
  Mat6 cov = Mat6::Zero();
  cov.diagonal() << Vec3::Constant(sigma_r * sigma_r), Vec3::Constant(sigma_t * sigma_t);
  auto f = LidarRelativePoseFactor::Create(T_rel, cov);
  ASSERT_TRUE(f);
  const Pose3 Tj = Ti * Pose3{Mat3::Identity(), Vec3(1.1, 0, 0)};
  const auto xi = PoseVec(Ti), xj = PoseVec(Tj);
  const double* params[2] = {xi.data(), xj.data()};
  Vec6 r;
  (*f)->Evaluate(params, r.data(), nullptr);
  EXPECT_NEAR(r[3], 0.1 / sigma_t, 1e-9);
  EXPECT_LT(r.head<3>().norm() + r.tail<2>().norm(), 1e-9);
  // A yaw error at node j of 0.01 rad reads r_rot,z = 0.01/σ_r.
  const Pose3 Tj2 = Ti * T_rel * Pose3{ExpSO3(Vec3(0, 0, 0.01)), Vec3::Zero()};
  const auto xj2 = PoseVec(Tj2);
  const double* params2[2] = {xi.data(), xj2.data()};
  (*f)->Evaluate(params2, r.data(), nullptr);
  EXPECT_NEAR(r[2], 0.01 / sigma_r, 1e-9);
  // Non-SPD covariances are rejected with a reason.
  Mat6 bad = cov;
  bad(0, 0) = -1e-6;
  auto fb = LidarRelativePoseFactor::Create(T_rel, bad);
  EXPECT_FALSE(fb);
  EXPECT_NE(fb.reason.find("positive definite"), std::string::npos);
  Mat6 nan = cov;
  nan(2, 3) = NAN;
  EXPECT_FALSE(LidarRelativePoseFactor::Create(T_rel, nan));
  Mat6 asym = cov;
  asym(0, 5) = 1e-3;
  EXPECT_FALSE(LidarRelativePoseFactor::Create(T_rel, asym));
}

// ---------------------------------------------------------------- Radar velocity

struct RadarScene {
  AnalyticTrajectory traj;
  Vec3 ba{0.03, -0.02, 0.05};
  Vec3 bg{0.004, -0.003, 0.002};
  Pose3 T_imu_radar{FromRollPitchYaw(0.02, -0.05, 0.1), Vec3(1.5, 0.3, 0.6)};
  double t_node = 0.4;

  // The state of node i, the raw gyro and the partial preintegration to t_node + n/400 s.
  std::vector<std::vector<double>> NodeBlocks(const Vec3& ba_est, const Vec3& bg_est) const {
    std::vector<double> bias(6);
    Eigen::Map<Vec3>{bias.data()} = ba_est;
    Eigen::Map<Vec3>{bias.data() + 3} = bg_est;
    const Vec3 v = traj.v(t_node);
    return {PoseVec({traj.R(t_node), traj.p(t_node)}), {v[0], v[1], v[2]}, bias};
  }
  RadarFactorContext Context(int n_samples, const Vec3& ba_lin, const Vec3& bg_lin) const {
    RadarFactorContext ctx;
    ctx.T_imu_radar = T_imu_radar;
    ctx.gyro_radps = traj.omega_radps + bg;
    ctx.partial = n_samples == 0
                      ? ImuPartialDelta::AtNode()
                      : ImuPartialDelta::From(Preintegrate(traj, t_node, n_samples / 400.0, 400.0,
                                                           ba, bg, ba_lin, bg_lin));
    if (n_samples == 0) {
      ctx.partial.ba_lin = ba_lin;
      ctx.partial.bg_lin = bg_lin;
    }
    ctx.gravity_mps2 = kGravity;
    ctx.sigma_mps = 0.1;
    return ctx;
  }
  // True radar-frame velocity at t = t_node + n/400 s.
  Vec3 TrueRadarVelocity(int n_samples) const {
    const double t = t_node + n_samples / 400.0;
    return T_imu_radar.R.transpose() *
           (traj.R(t).transpose() * traj.v(t) + traj.omega_radps.cross(T_imu_radar.p));
  }
};

double Eval(const ceres::CostFunction& f, const std::vector<std::vector<double>>& x) {
  const double* params[3] = {x[0].data(), x[1].data(), x[2].data()};
  double r;
  EXPECT_TRUE(f.Evaluate(params, &r, nullptr));
  return r;
}

TEST(RadarVelocityFactors, ZeroResidualAtTruthOnNodeAndBetweenNodes) {
  const RadarScene s;
  const Vec3 u = RadarBearing(0.3, -0.04);
  for (const int n : {0, 12}) {  // on the node; 30 ms after it
    const Vec3 v_R = s.TrueRadarVelocity(n);
    const RadarFactorContext ctx = s.Context(n, s.ba, s.bg);
    const RadarForwardVelocityFactor fwd(v_R.x(), ctx);
    const RadarRadialSpeedFactor rad(-u.dot(v_R), u, ctx);
    const auto x = s.NodeBlocks(s.ba, s.bg);
    // On the node: exact. Between nodes: only the Euler error of 30 ms of preintegration
    // (≤ ½·Δt_s·t·max|ȧ| ≈ 2.7e-4 m/s) remains.
    const double tol_mps = n == 0 ? 1e-12 : 3e-4;
    EXPECT_LT(std::abs(Eval(fwd, x)) * ctx.sigma_mps, tol_mps) << n;
    EXPECT_LT(std::abs(Eval(rad, x)) * ctx.sigma_mps, tol_mps) << n;
  }
}

TEST(RadarVelocityFactors, JacobiansMatchNumericThroughManifoldAndThePaper) {
  const RadarScene s;
  const Vec3 u = RadarBearing(-0.5, 0.05);
  PoseManifold pm;
  const std::vector<const ceres::Manifold*> m = {&pm, nullptr, nullptr};
  // State away from the linearisation biases (bias correction terms active).
  const auto x = s.NodeBlocks(s.ba + Vec3(0.05, 0.02, -0.03), s.bg + Vec3(0.01, -0.02, 0.015));
  for (const int n : {0, 30}) {
    const RadarFactorContext ctx = s.Context(n, s.ba, s.bg);
    const RadarForwardVelocityFactor fwd(3.0, ctx);
    const RadarRadialSpeedFactor rad(-2.0, u, ctx);
    std::string log;
    double err = 0;
    EXPECT_TRUE(CheckJacobians(fwd, m, x, 1e-6, &log, &err)) << "n " << n << log;
    std::printf("RadarForwardVelocityFactor (n=%d) max relative Jacobian error %.2e\n", n, err);
    EXPECT_TRUE(CheckJacobians(rad, m, x, 1e-6, &log, &err)) << "n " << n << log;
    std::printf("RadarRadialSpeedFactor (n=%d) max relative Jacobian error %.2e\n", n, err);
    const CorruptedJacobian bad(&rad, 2, 0, 4, 0.05);
    EXPECT_FALSE(CheckJacobians(bad, m, x, 1e-6));
  }
  // On the node the Jacobians are the paper's: s_x R_ri (R_iw v)^, s_x R_ri R_iw, s_x R_ri p_ir^.
  const RadarFactorContext ctx = s.Context(0, s.ba, s.bg);
  const RadarForwardVelocityFactor fwd(3.0, ctx);
  const double* params[3] = {x[0].data(), x[1].data(), x[2].data()};
  double r;
  Eigen::Matrix<double, 1, 7> J0;
  Eigen::Matrix<double, 1, 3> J1;
  Eigen::Matrix<double, 1, 6> J2;
  double* jac[3] = {J0.data(), J1.data(), J2.data()};
  ASSERT_TRUE(fwd.Evaluate(params, &r, jac));
  const Mat3 R_iw = s.traj.R(s.t_node).transpose();
  const Mat3 R_ri = s.T_imu_radar.R.transpose();
  const Eigen::RowVector3d sx = Eigen::RowVector3d::UnitX() / ctx.sigma_mps;
  const Vec3 v = s.traj.v(s.t_node);
  EXPECT_LT((J0.segment<3>(kPoseRot) - sx * R_ri * Skew(R_iw * v)).norm(), 1e-12);
  EXPECT_LT(J0.segment<3>(kPosePos).norm() + std::abs(J0[6]), 1e-15);
  EXPECT_LT((J1 - sx * R_ri * R_iw).norm(), 1e-12);
  EXPECT_LT((J2.tail<3>() - sx * R_ri * Skew(s.T_imu_radar.p)).norm(), 1e-12);
  EXPECT_LT(J2.head<3>().norm(), 1e-15);  // b_a does not enter on the node
}

TEST(RadarVelocityFactors, EffectOfBiasesAndExtrinsics) {
  RadarScene s;
  const auto x_true = s.NodeBlocks(s.ba, s.bg);
  const Vec3 v_R = s.TrueRadarVelocity(0);
  const RadarFactorContext ctx0 = s.Context(0, s.ba, s.bg);
  const double sig = ctx0.sigma_mps;

  // Gyro bias error δ at the node: e changes by s_x R_ri ((ω − b_g − δ) × p − (ω − b_g) × p)
  // = −s_x R_ri (δ × p_ir), exactly (the lever-arm term is linear in b_g).
  const RadarForwardVelocityFactor fwd(v_R.x(), ctx0);
  const Vec3 dbg(0.0, 0.0, 0.05);
  const auto x_bg = s.NodeBlocks(s.ba, s.bg + dbg);
  const double expect = -(s.T_imu_radar.R.transpose() * dbg.cross(s.T_imu_radar.p)).x();
  EXPECT_NEAR(Eval(fwd, x_bg) * sig - Eval(fwd, x_true) * sig, expect, 1e-12);
  EXPECT_GT(std::abs(expect), 0.005);  // δ_z × p_ir, rotated by the 0.1 rad mounting yaw: 7 mm/s

  // Lever arm matters only when ω ≠ 0: a factor built with p_ir = 0 is off by the ω × p term.
  RadarScene s0 = s;
  s0.T_imu_radar.p.setZero();
  const RadarForwardVelocityFactor fwd_nolever(v_R.x(), s0.Context(0, s.ba, s.bg));
  const Vec3 lever = s.T_imu_radar.R.transpose() * s.traj.omega_radps.cross(s.T_imu_radar.p);
  EXPECT_NEAR(Eval(fwd_nolever, x_true) * sig, -lever.x(), 1e-12);
  RadarScene s_still = s;
  s_still.traj.omega_radps.setZero();
  const Vec3 v_R_still = s_still.TrueRadarVelocity(0);
  RadarScene s_still0 = s_still;
  s_still0.T_imu_radar.p.setZero();
  const RadarForwardVelocityFactor fwd_still(v_R_still.x(), s_still0.Context(0, s.ba, s.bg));
  EXPECT_NEAR(Eval(fwd_still, s_still.NodeBlocks(s.ba, s.bg)), 0.0, 1e-12);

  // Radar mounting rotation: a 5° yaw error leaves the forward factor off by v_x (1 − cos 5°) −
  // v_y sin 5° — the measured residual matches the rotated prediction.
  RadarScene s_yaw = s;
  s_yaw.T_imu_radar.R = s.T_imu_radar.R * ExpSO3(Vec3(0, 0, 5.0 * M_PI / 180.0));
  const RadarForwardVelocityFactor fwd_yaw(v_R.x(), s_yaw.Context(0, s.ba, s.bg));
  EXPECT_NEAR(Eval(fwd_yaw, x_true) * sig, s_yaw.TrueRadarVelocity(0).x() - v_R.x(), 1e-12);
  EXPECT_GT(std::abs(s_yaw.TrueRadarVelocity(0).x() - v_R.x()), 1e-3);

  // Accelerometer bias (between nodes only): an error δ_a at node i shifts e by a ΔRᵀ ∂Δv/∂b_a δ_a
  // ≈ −a δ_a Δt (30 ms here); on the node it has no effect.
  const RadarFactorContext ctx30 = s.Context(12, s.ba, s.bg);
  const RadarForwardVelocityFactor fwd30(s.TrueRadarVelocity(12).x(), ctx30);
  const Vec3 dba(0.5, 0.0, 0.0);
  const double de = (Eval(fwd30, s.NodeBlocks(s.ba + dba, s.bg)) - Eval(fwd30, x_true)) * sig;
  const double expect_a = -(s.T_imu_radar.R.transpose() * dba).x() * 12 / 400.0;
  EXPECT_NEAR(de, expect_a, 0.05 * std::abs(expect_a));
  EXPECT_NEAR(Eval(fwd, s.NodeBlocks(s.ba + dba, s.bg)), Eval(fwd, x_true), 1e-12);

  // Forward vs radial: a lateral velocity error is invisible to the forward factor of a
  // boresight-aligned radar but seen by a 30°-azimuth radial factor (the paper's limitation).
  RadarScene s_al = s;
  s_al.T_imu_radar = Pose3{Mat3::Identity(), Vec3(1.5, 0, 0.6)};
  s_al.traj.omega_radps.setZero();
  const Vec3 v_al = s_al.TrueRadarVelocity(0);
  const Vec3 u30 = RadarBearing(30.0 * M_PI / 180.0, 0.0);
  const RadarFactorContext ca = s_al.Context(0, s.ba, s.bg);
  const RadarForwardVelocityFactor f_al(v_al.x(), ca);
  const RadarRadialSpeedFactor r_al(-u30.dot(v_al), u30, ca);
  auto x_lat = s_al.NodeBlocks(s.ba, s.bg);
  const Vec3 lateral_world = s_al.traj.R(s_al.t_node) * Vec3(0, 0.5, 0);  // 0.5 m/s along IMU y
  for (int k = 0; k < 3; ++k) x_lat[1][k] += lateral_world[k];
  EXPECT_NEAR(Eval(f_al, x_lat), 0.0, 1e-12);
  EXPECT_NEAR(Eval(r_al, x_lat) * sig, -0.5 * std::sin(30.0 * M_PI / 180.0), 1e-12);
}

TEST(RadarVelocityFactors, PartialPreintegrationVariance) {
  const RadarScene s;
  RadarFactorContext ctx = s.Context(40, s.ba, s.bg);
  const RadarForwardVelocityFactor plain(1.0, ctx);
  EXPECT_DOUBLE_EQ(plain.sigma_mps(), ctx.sigma_mps);
  ctx.add_partial_variance = true;
  ctx.v_imu_mps_for_noise = Vec3(10, 0, 0);
  const RadarForwardVelocityFactor with(1.0, ctx);
  // Forward-only velocity noise over 0.1 s: σ_a √Δt, rotated; rotation noise × 10 m/s is
  // perpendicular to x and adds little to the forward component.
  const double var_v = Noise().accel_noise_density * Noise().accel_noise_density * 0.1;
  EXPECT_GT(with.sigma_mps(), ctx.sigma_mps);
  EXPECT_NEAR(with.sigma_mps() * with.sigma_mps() - ctx.sigma_mps * ctx.sigma_mps, var_v,
              0.5 * var_v);
}

// ---------------------------------------------------------------- Priors, zero velocity

TEST(PosePriorFactor, ZeroAtPriorJacobiansAndWeight) {
  const Pose3 T0{FromRollPitchYaw(0.1, 0.2, -1.0), Vec3(3, 4, 5)};
  auto f = PosePriorFactor::Create(T0, SpdCovariance6());
  ASSERT_TRUE(f) << f.reason;
  const auto x0 = PoseVec(T0);
  const double* p0[1] = {x0.data()};
  Vec6 r;
  (*f)->Evaluate(p0, r.data(), nullptr);
  EXPECT_LT(r.norm(), 1e-12);
  PoseManifold pm;
  const Pose3 T1{T0.R * ExpSO3(Vec3(0.4, -0.3, 0.2)), T0.p + Vec3(0.1, 0.2, -0.3)};
  std::string log;
  EXPECT_TRUE(CheckJacobians(**f, {&pm}, {PoseVec(T1)}, 1e-6, &log)) << log;
  const CorruptedJacobian bad(f->get(), 0, 1, 4, 1.0);
  EXPECT_FALSE(CheckJacobians(bad, {&pm}, {PoseVec(T1)}, 1e-6));
  // Weight: a diagonal Σ gives r = δ/σ in the manifold's [δθ; δp] ordering.
  Mat6 cov = Mat6::Zero();
  cov.diagonal() << 1e-4, 1e-4, 1e-4, 0.01, 0.01, 0.01;
  auto g = PosePriorFactor::Create(T0, cov);
  ASSERT_TRUE(g);
  double x1[7];
  PoseManifold().Plus(x0.data(), std::array<double, 6>{0, 0, 0.002, 0.05, 0, 0}.data(), x1);
  const double* p1[1] = {x1};
  (*g)->Evaluate(p1, r.data(), nullptr);
  EXPECT_NEAR(r[2], 0.2, 1e-9);
  EXPECT_NEAR(r[3], 0.5, 1e-12);
  EXPECT_FALSE(PosePriorFactor::Create(T0, -cov));
}

TEST(GaugeAnchorFactor, HoldsPositionAndYawOnly) {
  const Pose3 T0{FromRollPitchYaw(0.1, -0.2, 2.5), Vec3(120, -40, 5)};
  const GaugeAnchorFactor f(T0, 0.01, 0.001);
  auto eval = [&f](const Pose3& T) {
    const auto x = PoseVec(T);
    const double* p[1] = {x.data()};
    Eigen::Vector4d r;
    f.Evaluate(p, r.data(), nullptr);
    return r;
  };
  EXPECT_LT(eval(T0).norm(), 1e-12);
  // Yaw about world z by 0.02 rad: r_yaw = 0.02 / σ_ψ; a rotation about world x or y is no yaw.
  EXPECT_NEAR(eval({ExpSO3(Vec3(0, 0, 0.02)) * T0.R, T0.p})[3], 20.0, 1e-9);
  EXPECT_LT(eval({ExpSO3(Vec3(0.05, 0, 0)) * T0.R, T0.p}).norm(), 1e-9);
  EXPECT_LT(eval({ExpSO3(Vec3(0, -0.07, 0)) * T0.R, T0.p}).norm(), 1e-9);
  const Eigen::Vector4d rp = eval({T0.R, T0.p + Vec3(0.01, -0.02, 0.03)});
  EXPECT_NEAR(rp[0], 1.0, 1e-9);
  EXPECT_NEAR(rp[1], -2.0, 1e-9);
  EXPECT_NEAR(rp[2], 3.0, 1e-9);
  PoseManifold pm;
  const Pose3 T1{T0.R * ExpSO3(Vec3(0.3, -0.2, 0.4)), T0.p + Vec3(0.5, 0.2, -0.3)};
  std::string log;
  EXPECT_TRUE(CheckJacobians(f, {&pm}, {PoseVec(T1)}, 1e-6, &log)) << log;
  const CorruptedJacobian bad(&f, 0, 3, kPoseRot + 1, 1.0);
  EXPECT_FALSE(CheckJacobians(bad, {&pm}, {PoseVec(T1)}, 1e-6));
}

TEST(TiltPriorFactor, RollPitchOnlyJacobiansAndWeight) {
  const Mat3 R0 = FromRollPitchYaw(0.05, -0.1, 1.2);
  Eigen::Matrix2d cov;
  cov << 1e-4, 2e-5, 2e-5, 4e-4;
  auto f = TiltPriorFactor::Create(R0, cov);
  ASSERT_TRUE(f) << f.reason;
  auto eval = [&f](const Pose3& T) {
    const auto x = PoseVec(T);
    const double* p[1] = {x.data()};
    Eigen::Vector2d r;
    (*f)->Evaluate(p, r.data(), nullptr);
    return r;
  };
  const Vec3 p0(10, -20, 3);
  EXPECT_LT(eval({R0, p0}).norm(), 1e-12);
  // Position and yaw about world z are the gauge: no residual.
  EXPECT_LT(eval({R0, p0 + Vec3(5, -3, 2)}).norm(), 1e-12);
  EXPECT_LT(eval({ExpSO3(Vec3(0, 0, 0.3)) * R0, p0}).norm(), 1e-9);
  // A world-x tilt of 0.01 rad with σ_x = 0.01: whitened |r| = 1 for a diagonal Σ.
  auto g = TiltPriorFactor::Create(R0, Eigen::Matrix2d(Eigen::Vector2d(1e-4, 4e-4).asDiagonal()));
  ASSERT_TRUE(g);
  const auto x1 = PoseVec({ExpSO3(Vec3(0.01, 0, 0)) * R0, p0});
  const double* p1[1] = {x1.data()};
  Eigen::Vector2d r;
  (*g)->Evaluate(p1, r.data(), nullptr);
  EXPECT_NEAR(r[0], 1.0, 1e-6);
  EXPECT_NEAR(r[1], 0.0, 1e-9);
  PoseManifold pm;
  const Pose3 T1{R0 * ExpSO3(Vec3(0.2, -0.3, 0.25)), p0};
  std::string log;
  EXPECT_TRUE(CheckJacobians(**f, {&pm}, {PoseVec(T1)}, 1e-6, &log)) << log;
  const CorruptedJacobian bad(f->get(), 0, 1, kPoseRot, 1.0);
  EXPECT_FALSE(CheckJacobians(bad, {&pm}, {PoseVec(T1)}, 1e-6));
  EXPECT_FALSE(TiltPriorFactor::Create(R0, -cov));
  Eigen::Matrix2d asym = cov;
  asym(0, 1) = 5e-5;
  EXPECT_FALSE(TiltPriorFactor::Create(R0, asym));
}

TEST(VelocityBiasPriorFactor, ZeroAtPriorJacobiansAndWeight) {
  const Vec3 v0(1, 2, 3), ba0(0.01, 0.02, 0.03), bg0(0.001, 0.002, 0.003);
  Mat9x9 cov = Mat9x9::Identity() * 0.01;
  cov.bottomRightCorner<3, 3>() = Mat3::Identity() * 1e-6;
  cov(0, 1) = cov(1, 0) = 0.005;
  auto f = VelocityBiasPriorFactor::Create(v0, ba0, bg0, cov);
  ASSERT_TRUE(f) << f.reason;
  std::vector<std::vector<double>> x = {{1, 2, 3}, {0.01, 0.02, 0.03, 0.001, 0.002, 0.003}};
  const double* p[2] = {x[0].data(), x[1].data()};
  Vec9 r;
  (*f)->Evaluate(p, r.data(), nullptr);
  EXPECT_LT(r.norm(), 1e-12);
  x[1][5] += 0.002;  // gyro z bias off by 2σ
  x[0][0] += 0.3;
  std::string log;
  EXPECT_TRUE(CheckJacobians(**f, {nullptr, nullptr}, x, 1e-7, &log)) << log;
  const double* p2[2] = {x[0].data(), x[1].data()};
  (*f)->Evaluate(p2, r.data(), nullptr);
  EXPECT_NEAR(r[8], 2.0, 1e-9);
  // The full Mahalanobis distance is rᵀr.
  Vec9 d = Vec9::Zero();
  d[0] = 0.3;
  d[8] = 0.002;
  EXPECT_NEAR(r.squaredNorm(), d.dot(cov.inverse() * d), 1e-6);
  Mat9x9 bad = cov;
  bad(8, 8) = 0.0;
  EXPECT_FALSE(VelocityBiasPriorFactor::Create(v0, ba0, bg0, bad));
}

TEST(ZeroVelocityFactor, ResidualAndJacobian) {
  const ZeroVelocityFactor f(0.01);
  std::vector<std::vector<double>> x = {{0.0, 0.0, 0.0}};
  const double* p[1] = {x[0].data()};
  double r[3];
  f.Evaluate(p, r, nullptr);
  EXPECT_EQ(Eigen::Map<Vec3>(r).norm(), 0.0);
  x = {{0.02, -0.01, 0.005}};
  std::string log;
  EXPECT_TRUE(CheckJacobians(f, {nullptr}, x, 1e-8, &log)) << log;
  const double* p2[1] = {x[0].data()};
  f.Evaluate(p2, r, nullptr);
  EXPECT_NEAR(r[0], 2.0, 1e-12);
  EXPECT_NEAR(r[1], -1.0, 1e-12);
}

}  // namespace
}  // namespace roamer::estimation
