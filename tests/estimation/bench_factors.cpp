// Cost of the estimation building blocks (Google Benchmark; never a pass/fail test).
//   cmake --build <build> --target bench_estimation_factors && <build>/tests/estimation/bench_estimation_factors
#include <benchmark/benchmark.h>

#include "imu_test_helpers.h"
#include "roamer/core/radar_geometry.h"
#include "roamer/estimation/imu_factor.h"
#include "roamer/estimation/lidar_relative_pose_factor.h"
#include "roamer/estimation/marginalization.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/radar_velocity_factors.h"

namespace roamer::estimation {
namespace {

const AnalyticTrajectory kTraj;

void BM_PreintegrateSample(benchmark::State& state) {
  ImuPreintegration pre(Vec3::Zero(), Vec3::Zero(), ImuNoiseParams{});
  const Vec3 a = kTraj.specific_force(0.1), w = kTraj.omega_radps;
  for (auto _ : state) {
    pre.Integrate(a, w, 0.0025);
    benchmark::DoNotOptimize(pre.dv());
  }
}
BENCHMARK(BM_PreintegrateSample);

struct Node {
  double pose[7], vel[3], bias[6] = {0, 0, 0, 0, 0, 0};
  explicit Node(double t) {
    PoseToBlock({kTraj.R(t), kTraj.p(t)}, pose);
    Eigen::Map<Vec3>{vel} = kTraj.v(t);
  }
};

void BM_ImuFactorEvaluateWithJacobians(benchmark::State& state) {
  const ImuPreintegration pre = Preintegrate(kTraj, 0.0, 0.1, 400.0, Vec3::Zero(), Vec3::Zero(),
                                             Vec3::Zero(), Vec3::Zero());
  const ImuFactor f(&pre, kGravity);
  Node i(0.0), j(0.1);
  const double* p[6] = {i.pose, i.vel, i.bias, j.pose, j.vel, j.bias};
  double r[15], J0[105], J1[45], J2[90], J3[105], J4[45], J5[90];
  double* J[6] = {J0, J1, J2, J3, J4, J5};
  for (auto _ : state) {
    f.Evaluate(p, r, J);
    benchmark::DoNotOptimize(r[0]);
  }
}
BENCHMARK(BM_ImuFactorEvaluateWithJacobians);

void BM_LidarFactorEvaluateWithJacobians(benchmark::State& state) {
  const Pose3 Ti{kTraj.R(0.0), kTraj.p(0.0)}, Tj{kTraj.R(0.1), kTraj.p(0.1)};
  auto f = LidarRelativePoseFactor::Create(Ti.Inverse() * Tj, Mat6::Identity() * 1e-4);
  Node i(0.0), j(0.1);
  const double* p[2] = {i.pose, j.pose};
  double r[6], J0[42], J1[42];
  double* J[2] = {J0, J1};
  for (auto _ : state) {
    (*f)->Evaluate(p, r, J);
    benchmark::DoNotOptimize(r[0]);
  }
}
BENCHMARK(BM_LidarFactorEvaluateWithJacobians);

void BM_RadarRadialFactorEvaluateWithJacobians(benchmark::State& state) {
  RadarFactorContext ctx;
  ctx.T_imu_radar = Pose3{Mat3::Identity(), Vec3(1.5, 0, 0.6)};
  ctx.gyro_radps = kTraj.omega_radps;
  ctx.partial = ImuPartialDelta::From(Preintegrate(kTraj, 0.0, 0.03, 400.0, Vec3::Zero(),
                                                   Vec3::Zero(), Vec3::Zero(), Vec3::Zero()));
  const RadarRadialSpeedFactor f(-3.0, RadarBearing(0.2, -0.04), ctx);
  Node i(0.0);
  const double* p[3] = {i.pose, i.vel, i.bias};
  double r, J0[7], J1[3], J2[6];
  double* J[3] = {J0, J1, J2};
  for (auto _ : state) {
    f.Evaluate(p, &r, J);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_RadarRadialFactorEvaluateWithJacobians);

// Marginalising one node (pose, velocity, bias) connected by an IMU and a LiDAR factor to the
// next node, plus an existing 15-dim prior on it: the smoother's per-step marginalisation.
void BM_MarginalizeOneNode(benchmark::State& state) {
  const ImuPreintegration pre = Preintegrate(kTraj, 0.0, 0.1, 400.0, Vec3::Zero(), Vec3::Zero(),
                                             Vec3::Zero(), Vec3::Zero());
  const Pose3 Ti{kTraj.R(0.0), kTraj.p(0.0)}, Tj{kTraj.R(0.1), kTraj.p(0.1)};
  Node i(0.0), j(0.1);
  for (auto _ : state) {
    MarginalizationInfo info;
    info.AddResidualBlock(new ImuFactor(&pre, kGravity), nullptr,
                          {i.pose, i.vel, i.bias, j.pose, j.vel, j.bias}, {0, 1, 2});
    info.AddResidualBlock(
        LidarRelativePoseFactor::Create(Ti.Inverse() * Tj, Mat6::Identity() * 1e-4)
            .value->release(),
        nullptr, {i.pose, j.pose}, {0});
    benchmark::DoNotOptimize(info.Marginalize());
  }
}
BENCHMARK(BM_MarginalizeOneNode);

}  // namespace
}  // namespace roamer::estimation

BENCHMARK_MAIN();
