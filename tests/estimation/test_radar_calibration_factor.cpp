// Calibration factors: the radar velocity factor with online calibration (time offset δt,
// mounting correction δφ) and the LiDAR relative-pose factor with the odometry's time offset:
// zero residual at the true calibration, analytic vs numeric Jacobians through the manifold (with
// negative controls), reduction to the uncalibrated factor, and the effect of each calibration.
#include <gtest/gtest.h>

#include <cmath>

#include "imu_test_helpers.h"
#include "jacobian_check.h"
#include "roamer/core/radar_geometry.h"
#include "roamer/estimation/lidar_relative_pose_factor.h"
#include "roamer/estimation/lidar_time_offset_factor.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/radar_calibrated_velocity_factor.h"

namespace roamer::estimation {
namespace {

using testing::CheckJacobians;
using testing::CorruptedJacobian;

std::vector<double> PoseVec(const Pose3& T) {
  std::vector<double> x(7);
  PoseToBlock(T, x.data());
  return x;
}

struct Scene {
  AnalyticTrajectory traj;
  Vec3 ba{0.03, -0.02, 0.05};
  Vec3 bg{0.004, -0.003, 0.002};
  Pose3 T_nominal{FromRollPitchYaw(0.02, -0.05, 0.1), Vec3(1.5, 0.3, 0.6)};
  double t_node = 0.4;

  std::vector<std::vector<double>> Blocks(const Vec3& ba_est, const Vec3& bg_est, double td, const Vec3& dphi) const {
    std::vector<double> bias(6);
    Eigen::Map<Vec3>{bias.data()} = ba_est;
    Eigen::Map<Vec3>{bias.data() + 3} = bg_est;
    const Vec3 v = traj.v(t_node);
    return {PoseVec({traj.R(t_node), traj.p(t_node)}), {v[0], v[1], v[2]}, bias, {td}, {dphi[0], dphi[1], dphi[2]}};
  }
  // Context for a stamp n IMU samples (400 Hz) after the node.
  RadarFactorContext Context(int n) const {
    RadarFactorContext ctx;
    ctx.T_imu_radar = T_nominal;
    ctx.gyro_radps = traj.omega_radps + bg;
    ctx.partial = n == 0 ? ImuPartialDelta::AtNode()
                         : ImuPartialDelta::From(Preintegrate(traj, t_node, n / 400.0, 400.0, ba, bg, ba, bg));
    ctx.partial.ba_lin = ba;
    ctx.partial.bg_lin = bg;
    ctx.gravity_mps2 = kGravity;
    ctx.sigma_mps = 0.1;
    return ctx;
  }
  Vec3 Accel(int n) const { return traj.specific_force(t_node + n / 400.0) + ba; }
  // Radar-frame velocity at time t with the true mounting R_nom Exp(dphi).
  Vec3 RadarVelocity(double t, const Vec3& dphi) const {
    const Mat3 R_ir = T_nominal.R * ExpSO3(dphi);
    return R_ir.transpose() * (traj.R(t).transpose() * traj.v(t) + traj.omega_radps.cross(T_nominal.p));
  }
};

double Eval(const ceres::CostFunction& f, const std::vector<std::vector<double>>& x) {
  std::vector<const double*> p;
  for (const auto& b : x) p.push_back(b.data());
  double r = 0;
  EXPECT_TRUE(f.Evaluate(p.data(), &r, nullptr));
  return r;
}

TEST(RadarCalibratedVelocityFactor, ZeroResidualAtTheTrueOffsetAndMounting) {
  const Scene s;
  const Vec3 u = RadarBearing(0.3, -0.04);
  const Vec3 dphi(0.004, -0.006, 0.035);
  const double td = 0.025;
  // The stamp is 12 samples after the node; the beam was taken td earlier (the truth there).
  const int n = 12;
  const double t_stamp = s.t_node + n / 400.0;
  const Vec3 v_R = s.RadarVelocity(t_stamp - td, dphi);
  const RadarFactorContext ctx = s.Context(n);
  const RadarCalibratedVelocityFactor fwd(Vec3::UnitX(), v_R.x(), ctx, s.Accel(n), ctx.gyro_radps);
  const RadarCalibratedVelocityFactor rad(-u, -u.dot(v_R), ctx, s.Accel(n), ctx.gyro_radps);
  const auto x = s.Blocks(s.ba, s.bg, td, dphi);
  // First order in δt: the remainder is ½ δt² |v̈_I| (|v̈| ≲ 3 m/s³ here: ~1e-3 m/s) plus the
  // preintegration's Euler error (≤ 3e-4 m/s).
  EXPECT_LT(std::abs(Eval(fwd, x)) * ctx.sigma_mps, 2e-3);
  EXPECT_LT(std::abs(Eval(rad, x)) * ctx.sigma_mps, 2e-3);
  // The nominal calibration misses by far more.
  const auto x_nom = s.Blocks(s.ba, s.bg, 0.0, Vec3::Zero());
  EXPECT_GT(std::abs(Eval(fwd, x_nom)) * ctx.sigma_mps + std::abs(Eval(rad, x_nom)) * ctx.sigma_mps, 0.05);
}

TEST(RadarCalibratedVelocityFactor, ReducesToTheUncalibratedFactorAtZeroCalibration) {
  const Scene s;
  const Vec3 u = RadarBearing(-0.5, 0.05);
  for (const int n : {0, 30}) {
    const RadarFactorContext ctx = s.Context(n);
    const RadarRadialSpeedFactor plain(-2.0, u, ctx);
    const RadarCalibratedVelocityFactor cal(-u, -2.0, ctx, s.Accel(n), ctx.gyro_radps);
    const auto x = s.Blocks(s.ba + Vec3(0.05, 0.02, -0.03), s.bg + Vec3(0.01, -0.02, 0.015), 0.0, Vec3::Zero());
    const double* p[5] = {x[0].data(), x[1].data(), x[2].data(), x[3].data(), x[4].data()};
    double r0, r1;
    Eigen::Matrix<double, 1, 7> A0, B0;
    Eigen::Matrix<double, 1, 3> A1, B1, B4;
    Eigen::Matrix<double, 1, 6> A2, B2;
    double B3;
    double* ja[3] = {A0.data(), A1.data(), A2.data()};
    double* jb[5] = {B0.data(), B1.data(), B2.data(), &B3, B4.data()};
    ASSERT_TRUE(plain.Evaluate(p, &r0, ja));
    ASSERT_TRUE(cal.Evaluate(p, &r1, jb));
    EXPECT_NEAR(r0, r1, 1e-12);
    EXPECT_LT((A0 - B0).norm() + (A1 - B1).norm() + (A2 - B2).norm(), 1e-10) << n;
  }
}

TEST(RadarCalibratedVelocityFactor, JacobiansMatchNumericThroughManifold) {
  const Scene s;
  const Vec3 u = RadarBearing(-0.5, 0.05);
  PoseManifold pm;
  const std::vector<const ceres::Manifold*> m = {&pm, nullptr, nullptr, nullptr, nullptr};
  // Away from every linearisation point: bias corrections, δt and δφ all active.
  const auto x = s.Blocks(s.ba + Vec3(0.05, 0.02, -0.03), s.bg + Vec3(0.01, -0.02, 0.015), 0.031,
                          Vec3(0.01, -0.02, 0.04));
  for (const int n : {0, 30}) {
    const RadarFactorContext ctx = s.Context(n);
    // A mean gyro unlike the instantaneous one: the offset term's and the lever arm's rates differ.
    const Vec3 gyro_mean = ctx.gyro_radps + Vec3(0.02, -0.01, 0.03);
    const RadarCalibratedVelocityFactor fwd(Vec3::UnitX(), 3.0, ctx, s.Accel(n), gyro_mean);
    const RadarCalibratedVelocityFactor rad(-u, -2.0, ctx, s.Accel(n), gyro_mean);
    std::string log;
    double err = 0;
    EXPECT_TRUE(CheckJacobians(fwd, m, x, 1e-6, &log, &err)) << "n " << n << log;
    std::printf("RadarCalibratedVelocityFactor forward (n=%d) max relative Jacobian error %.2e\n", n, err);
    EXPECT_TRUE(CheckJacobians(rad, m, x, 1e-6, &log, &err)) << "n " << n << log;
    std::printf("RadarCalibratedVelocityFactor radial (n=%d) max relative Jacobian error %.2e\n", n, err);
    // Negative controls: a wrong entry in the δt and in the δφ Jacobian fails the check.
    EXPECT_FALSE(CheckJacobians(CorruptedJacobian(&rad, 3, 0, 0, 0.05), m, x, 1e-6));
    EXPECT_FALSE(CheckJacobians(CorruptedJacobian(&rad, 4, 0, 2, 0.05), m, x, 1e-6));
  }
}

TEST(RadarCalibratedVelocityFactor, EffectOfTimeOffsetAndMounting) {
  const Scene s;
  const int n = 0;
  const RadarFactorContext ctx = s.Context(n);
  const Vec3 v_R = s.RadarVelocity(s.t_node, Vec3::Zero());
  const RadarCalibratedVelocityFactor fwd(Vec3::UnitX(), v_R.x(), ctx, s.Accel(n), ctx.gyro_radps);
  // δt: the residual moves by −δt · s_xᵀ R_ri v̇_I (first order), the acceleration the IMU sees.
  const double td = 0.02;
  const Vec3 y = s.traj.R(s.t_node).transpose() * s.traj.v(s.t_node);
  const Vec3 v_dot = s.traj.specific_force(s.t_node) + s.traj.R(s.t_node).transpose() * kGravityWorld -
                     s.traj.omega_radps.cross(y);
  const double expect = -td * (s.T_nominal.R.transpose() * v_dot).x() / ctx.sigma_mps;
  EXPECT_NEAR(Eval(fwd, s.Blocks(s.ba, s.bg, td, Vec3::Zero())), expect, 1e-9);
  EXPECT_GT(std::abs(expect), 0.1);  // this trajectory accelerates: δt is visible
  // δφ about the radar z (yaw): the forward reading picks up the lateral speed, to first order
  // s_xᵀ Exp(δφ)ᵀ v_R = v_x + δψ v_y.
  const double dpsi = 0.02;
  EXPECT_NEAR(Eval(fwd, s.Blocks(s.ba, s.bg, 0.0, Vec3(0, 0, dpsi))) * ctx.sigma_mps, dpsi * v_R.y(),
              2e-4 * std::abs(v_R.norm()));
}


// ---------------------------------------------------------------- LiDAR time offset

struct LidarScene {
  AnalyticTrajectory traj;
  double t_a = 0.4, t_b = 0.5;
  Vec3 ba{0.03, -0.02, 0.05};
  Vec3 bg{0.004, -0.003, 0.002};
  Pose3 T(double t) const { return {traj.R(t), traj.p(t)}; }
  std::vector<std::vector<double>> Blocks(double td) const {
    const Vec3 va = traj.v(t_a), vb = traj.v(t_b);
    return {PoseVec(T(t_a)), {va[0], va[1], va[2]}, PoseVec(T(t_b)), {vb[0], vb[1], vb[2]}, {td}};
  }
  // The increment the odometry reports when its stamps are late by td.
  Pose3 Measured(double td) const { return T(t_a - td).Inverse() * T(t_b - td); }
  // The IMU's carry of the node at t back to t − s (samples with the biases, integrated at them).
  LidarEndCarry Carry(double t, double s) const {
    const ImuPreintegration pre = s > 0.0 ? Preintegrate(traj, t - s, s, 400.0, ba, bg, ba, bg)
                                          : Preintegrate(traj, t, -s, 400.0, ba, bg, ba, bg);
    return LidarEndCarry::FromImu(s, pre.dR(), pre.dv(), pre.dp(), traj.omega_radps, kGravity);
  }
};

Mat6 Cov() { return Mat6::Identity() * 1e-4; }

// Whitened residual back in [rad, m] (Cov() = 1e-4 I).
double ResidualNorm(const LidarTimeOffsetFactor& f, const std::vector<std::vector<double>>& x) {
  Vec6 r;
  const double* p[5] = {x[0].data(), x[1].data(), x[2].data(), x[3].data(), x[4].data()};
  EXPECT_TRUE(f.Evaluate(p, r.data(), nullptr));
  return (r * 1e-2).norm();
}

TEST(LidarTimeOffsetFactor, CarryIsTheStateAtTheEarlierInstant) {
  // R_τ = R A, v_τ = v + c_v + R b_v, p_τ = p − s v + c_p + R b_p against the trajectory at t − s,
  // for a late (s > 0) and an early (s < 0) stamp; 400 Hz Euler over 30 ms.
  const LidarScene s;
  for (const double td : {0.03, -0.03}) {
    const LidarEndCarry c = s.Carry(s.t_b, td);
    const Mat3 R = s.traj.R(s.t_b);
    const Vec3 v = s.traj.v(s.t_b), p = s.traj.p(s.t_b);
    const double rot_err = LogSO3((R * c.R_shift).transpose() * s.traj.R(s.t_b - td)).norm();
    const double vel_err = (v + c.v_world_mps + R * c.v_body_mps - s.traj.v(s.t_b - td)).norm();
    const double pos_err = (p - td * v + c.p_world_m + R * c.p_body_m - s.traj.p(s.t_b - td)).norm();
    std::printf("carry over %+.3f s: rotation %.1e rad, velocity %.1e m/s, position %.1e m\n", td, rot_err, vel_err,
                pos_err);
    EXPECT_LT(rot_err, 1e-9);  // constant ω: exact
    EXPECT_LT(vel_err, 5e-4);  // Euler: ~½ |ȧ| Δt T (measured 1.2e-4, 1.4e-4)
    EXPECT_LT(pos_err, 1e-5);  // measured 1.9e-6
    // Without the IMU (node velocity, no acceleration) the position is off by ½ a s² ≈ 1 mm.
    EXPECT_GT((p - td * v - s.traj.p(s.t_b - td)).norm(), 20.0 * pos_err);
  }
}

TEST(LidarTimeOffsetFactor, ZeroResidualAtTheTrueOffset) {
  const LidarScene s;
  const double td = 0.04;
  auto f = LidarTimeOffsetFactor::Create(s.Measured(td), Cov(), s.Carry(s.t_a, td), s.Carry(s.t_b, td));
  auto first_order = LidarTimeOffsetFactor::CreateFirstOrder(s.Measured(td), Cov(), s.t_b - s.t_a);
  ASSERT_TRUE(f && first_order) << f.reason;
  // The IMU carries each end exactly up to the 400 Hz Euler error; the first-order carry (node
  // velocity, one rate) leaves ½ td² |a| ≲ 2 mm per end.
  const double at_truth = ResidualNorm(**f, s.Blocks(td)), at_zero = ResidualNorm(**f, s.Blocks(0.0));
  const double first_order_at_truth = ResidualNorm(**first_order, s.Blocks(td));
  std::printf("LiDAR increment error: %.2e at the true offset (first-order carry %.2e), %.2e at zero\n", at_truth,
              first_order_at_truth, at_zero);
  EXPECT_LT(at_truth, 1e-5);  // measured 2.1e-6 (first-order 2.1e-4)
  EXPECT_GT(first_order_at_truth, 10.0 * at_truth);
  // Over a 0.1 s increment the offset shows only through the change of velocity and rate
  // (|a| ≈ 2 m/s², ω × v): 40 ms leave ~1.6 cm.
  EXPECT_GT(at_zero, 0.01);
  // Linear in ε = δt − δt̂ around the carry's offset: built at 35 ms, the residual at 40 ms is
  // still within ½ ε² |a| of zero.
  auto f35 = LidarTimeOffsetFactor::Create(s.Measured(td), Cov(), s.Carry(s.t_a, 0.035), s.Carry(s.t_b, 0.035));
  ASSERT_TRUE(f35);
  EXPECT_LT(ResidualNorm(**f35, s.Blocks(td)), 1e-4);
}

TEST(LidarTimeOffsetFactor, ReducesToTheRelativePoseFactorAtZeroOffset) {
  const LidarScene s;
  const Pose3 Tm = s.Measured(0.03) * Pose3{ExpSO3(Vec3(0.01, -0.02, 0.015)), Vec3(0.05, -0.02, 0.03)};
  auto g = LidarRelativePoseFactor::Create(Tm, Cov());
  ASSERT_TRUE(g);
  // Carries at s = 0: the first-order one, and the IMU's over an empty interval.
  auto f1 = LidarTimeOffsetFactor::CreateFirstOrder(Tm, Cov(), s.t_b - s.t_a);
  const LidarEndCarry empty =
      LidarEndCarry::FromImu(0.0, Mat3::Identity(), Vec3::Zero(), Vec3::Zero(), Vec3(0.3, 0.1, -0.2), kGravity);
  auto f2 = LidarTimeOffsetFactor::Create(Tm, Cov(), empty, LidarEndCarry::FirstOrder(Vec3(-0.1, 0.4, 0.2)));
  ASSERT_TRUE(f1 && f2);
  const auto x = s.Blocks(0.0);
  const double* p5[5] = {x[0].data(), x[1].data(), x[2].data(), x[3].data(), x[4].data()};
  const double* p2[2] = {x[0].data(), x[2].data()};
  Vec6 r1, r2;
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> A0, A1, B0, B2;
  Eigen::Matrix<double, 6, 3, Eigen::RowMajor> B1, B3;
  Vec6 B4;
  double* ja[2] = {A0.data(), A1.data()};
  double* jb[5] = {B0.data(), B1.data(), B2.data(), B3.data(), B4.data()};
  ASSERT_TRUE((*g)->Evaluate(p2, r1.data(), ja));
  for (const auto* f : {f1->get(), f2->get()}) {
    ASSERT_TRUE(f->Evaluate(p5, r2.data(), jb));
    EXPECT_LT((r1 - r2).norm(), 1e-12);
    EXPECT_LT((A0 - B0).norm() + (A1 - B2).norm(), 1e-9);
    EXPECT_LT(B1.norm() + B3.norm(), 1e-15);  // velocities enter only through δt
  }
}

TEST(LidarTimeOffsetFactor, JacobiansMatchNumericThroughManifold) {
  const LidarScene s;
  PoseManifold pm;
  const std::vector<const ceres::Manifold*> m = {&pm, nullptr, &pm, nullptr, nullptr};
  const Pose3 Tm = s.Measured(0.04) * Pose3{ExpSO3(Vec3(0.01, -0.02, 0.015)), Vec3(0.05, -0.02, 0.03)};
  // Carries at 0 (the first-order form), at a late and at an early linearisation offset.
  for (const double s_lin : {0.0, 0.035, -0.02}) {
    auto f = s_lin == 0.0 ? LidarTimeOffsetFactor::CreateFirstOrder(Tm, Cov(), s.t_b - s.t_a)
                          : LidarTimeOffsetFactor::Create(Tm, Cov(), s.Carry(s.t_a, s_lin), s.Carry(s.t_b, s_lin));
    ASSERT_TRUE(f);
    for (const double td : {0.0, 0.037}) {
      auto x = s.Blocks(td);
      x[1][0] += 0.3;  // velocities and poses off the truth
      x[3][2] -= 0.2;
      x[0][3] += 0.05;
      std::string log;
      double err = 0;
      EXPECT_TRUE(CheckJacobians(**f, m, x, 1e-6, &log, &err)) << "s " << s_lin << " td " << td << log;
      std::printf("LidarTimeOffsetFactor (s=%.3f, td=%.3f) max relative Jacobian error %.2e\n", s_lin, td, err);
      EXPECT_FALSE(CheckJacobians(CorruptedJacobian(f->get(), 4, 2, 0, 0.5), m, x, 1e-6));
      EXPECT_FALSE(CheckJacobians(CorruptedJacobian(f->get(), 1, 4, 1, 0.5), m, x, 1e-6));
      // the translation rows' dependence on the rotation (R [b_p − ε b_v]× in the carry)
      EXPECT_FALSE(CheckJacobians(CorruptedJacobian(f->get(), 0, 4, 1, 0.05), m, x, 1e-6));
    }
  }
}

TEST(LidarTimeOffsetFactor, RejectsNonFiniteCarries) {
  const LidarScene s;
  LidarEndCarry bad = LidarEndCarry::FirstOrder(Vec3::Zero());
  bad.p_body_m.x() = std::nan("");
  EXPECT_FALSE(LidarTimeOffsetFactor::Create(s.Measured(0.0), Cov(), bad, LidarEndCarry::FirstOrder(Vec3::Zero())));
  EXPECT_FALSE(LidarTimeOffsetFactor::CreateFirstOrder(s.Measured(0.0), Cov(), 0.0));
}

}  // namespace
}  // namespace roamer::estimation
