// Unit tests of the smoother's helpers: static initialiser, standstill detector, IMU buffer,
// IMU-rate propagator, params validation and YAML loader, estimate writer.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "roamer/config/estimation_yaml.h"
#include "roamer/core/time.h"
#include "roamer/estimation/estimate_writer.h"
#include "roamer/estimation/imu_partial_preintegrator.h"
#include "roamer/estimation/initializer.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/estimation/standstill_detector.h"
#include "roamer/estimation/state_propagator.h"
#include "synthetic_drive.h"

namespace roamer::estimation {
namespace {

using smoother_test::StampOf;

std::vector<ImuSample> RestSamples(double roll, double pitch, double g, const Vec3& bg,
                                   double seconds, uint32_t seed, double accel_sigma = 0.0118,
                                   double gyro_sigma = 0.00244) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Mat3 R = FromRollPitchYaw(roll, pitch, 0.7);  // yaw must not matter
  std::vector<ImuSample> out;
  for (int k = 0; k * 0.0025 <= seconds; ++k) {
    ImuSample s;
    s.stamp_ns = StampOf(k * 0.0025);
    s.accel_mps2 = R.transpose() * Vec3(0, 0, g) + Vec3(n(rng), n(rng), n(rng)) * accel_sigma;
    s.gyro_radps = bg + Vec3(n(rng), n(rng), n(rng)) * gyro_sigma;
    out.push_back(s);
  }
  return out;
}

// GIVEN 1.2 s at rest with a tilted mount and a gyro bias
// WHEN the initialiser sees it
// THEN roll, pitch, |g| and b_g are recovered to within the noise's standard error.
TEST(StaticInitializer, RecoversRollPitchGravityGyroBias) {
  const double roll = 0.05, pitch = -0.08, g = 9.81;
  const Vec3 bg(0.003, -0.002, 0.001);
  StaticInitializer init(InitializerParams{});
  std::optional<InitialEstimate> e;
  for (const auto& s : RestSamples(roll, pitch, g, bg, 1.2, 7)) {
    if (!e) e = init.AddImu(s);
  }
  ASSERT_TRUE(e.has_value()) << init.LastReason();
  const Vec3 rpy = RollPitchYaw(e->R_world_imu);
  // 400 samples, σ_a = 0.0118 → σ(mean) ≈ 6e-4 m/s² → ~6e-5 rad; allow 10x.
  EXPECT_NEAR(rpy.x(), roll, 6e-4);
  EXPECT_NEAR(rpy.y(), pitch, 6e-4);
  EXPECT_NEAR(rpy.z(), 0.0, 1e-12);
  EXPECT_NEAR(e->gravity_mps2, g, 3e-3);
  EXPECT_LT((e->gyro_bias_radps - bg).norm(), 1e-3);
  EXPECT_GE(e->samples, 390);
}

TEST(StaticInitializer, WaitsWhileMovingAndIgnoresBadSamples) {
  StaticInitializer init(InitializerParams{});
  // Shaking: accel std 0.5 m/s² → never initialises.
  for (const auto& s : RestSamples(0, 0, 9.81, Vec3::Zero(), 2.0, 3, 0.5)) {
    EXPECT_FALSE(init.AddImu(s).has_value());
  }
  EXPECT_NE(std::string(init.LastReason()).find("moving"), std::string::npos);
  ImuSample nan;
  nan.stamp_ns = StampOf(5.0);
  nan.accel_mps2.x() = std::nan("");
  EXPECT_FALSE(init.AddImu(nan).has_value());
  EXPECT_EQ(init.ignored_samples(), 1u);
}

TEST(StaticInitializer, SlidingSegmentInitialisesAfterMotionStops) {
  StaticInitializer init(InitializerParams{});
  auto moving = RestSamples(0, 0, 9.81, Vec3::Zero(), 1.0, 3, 0.5);
  auto rest = RestSamples(0.02, 0.01, 9.81, Vec3::Zero(), 1.5, 4);
  std::optional<InitialEstimate> e;
  for (const auto& s : moving) init.AddImu(s);
  for (auto s : rest) {
    s.stamp_ns += SecondsToNs(1.01);
    if (!e) e = init.AddImu(s);
  }
  ASSERT_TRUE(e.has_value());
  // A full second after the motion (the segment may include the last ~10 ms of it).
  EXPECT_GE(smoother_test::TimeOf(e->stamp_ns), 1.98);
  EXPECT_NEAR(RollPitchYaw(e->R_world_imu).x(), 0.02, 1e-3);
}

TEST(StandstillDetector, ImuQuietAndRadarZero) {
  StandstillParams p;
  StandstillDetector d(p, /*use_radar=*/true);
  for (const auto& s : RestSamples(0, 0, 9.81, Vec3::Zero(), 1.0, 5)) d.AddImu(s);
  // No radar yet: with radar fused the detector refuses.
  EXPECT_FALSE(d.IsStill(StampOf(1.0)));
  for (double t = 0.5; t <= 1.0; t += 0.0158) {
    RadarVelocityMeasurement m;
    m.stamp_ns = StampOf(t);
    m.valid = true;
    m.radial_speed_mps = 0.02;
    d.AddRadar(m);
  }
  EXPECT_TRUE(d.IsStill(StampOf(1.0)));
  // One beam reading motion → not still.
  RadarVelocityMeasurement fast;
  fast.stamp_ns = StampOf(0.99);
  fast.valid = true;
  fast.radial_speed_mps = -0.5;
  d.AddRadar(fast);
  EXPECT_FALSE(d.IsStill(StampOf(1.0)));
  // IMU only: still.
  d.set_use_radar(false);
  EXPECT_TRUE(d.IsStill(StampOf(1.0)));
}

TEST(StandstillDetector, VibrationIsMotion) {
  StandstillDetector d(StandstillParams{}, false);
  for (const auto& s : RestSamples(0, 0, 9.81, Vec3::Zero(), 1.0, 5, 0.3)) d.AddImu(s);
  EXPECT_FALSE(d.IsStill(StampOf(1.0)));
  // Window not covered (before the data) → not still.
  EXPECT_FALSE(d.IsStill(StampOf(0.1)));
}

TEST(SmootherImuBuffer, SegmentsClipAndInterpolate) {
  SmootherImuBuffer b;
  for (int k = 0; k <= 10; ++k) {
    ImuSample s;
    s.stamp_ns = StampOf(k * 0.0025);
    s.accel_mps2 = Vec3(k, 0, 0);  // linear in time: the midpoint rule integrates it exactly
    s.gyro_radps = Vec3(0, 0, 2.0 * k);
    ASSERT_TRUE(b.Add(s));
  }
  ImuSample dup;
  dup.stamp_ns = StampOf(0.0);
  EXPECT_FALSE(b.Add(dup));
  // ∫ a dt from 1.3 to 7.9 sample periods of a(t) = t/period.
  double integral = 0.0, total = 0.0;
  const double P = 0.0025;
  total = b.Segments(StampOf(1.3 * P), StampOf(7.9 * P),
                     [&](const Vec3& a, const Vec3&, double dt) { integral += a.x() * dt; });
  EXPECT_NEAR(total, 6.6 * P, 1e-12);
  EXPECT_NEAR(integral, 0.5 * (7.9 * 7.9 - 1.3 * 1.3) * P, 1e-9);
  Vec3 a = Vec3::Zero(), w = Vec3::Zero();
  b.Interpolate(StampOf(2.5 * P), &a, &w);
  EXPECT_NEAR(a.x(), 2.5, 1e-9);
  EXPECT_NEAR(w.z(), 5.0, 1e-9);
  EXPECT_TRUE(b.Covers(StampOf(0.0), StampOf(10 * P)));
  EXPECT_FALSE(b.Covers(StampOf(0.0), StampOf(11 * P)));
}

// GIVEN jittered noisy IMU samples and a node between two of them
// WHEN the partial preintegrations to the beam times of its interval are taken from one shared
//      walk (beams between samples, on a sample, on the node, twice at one time, past the buffer,
//      and one out of order)
// THEN each equals a fresh preintegration from the node to that beam (the per-beam way) to 1e-12
//      relative, and the deltas are not all the same (the comparison can fail)
TEST(ImuPartialPreintegrator, SharedWalkEqualsPerBeamPreintegration) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  SmootherImuBuffer b;
  int64_t t_ns = StampOf(10.0);
  for (int k = 0; k < 60; ++k) {
    ImuSample s;
    s.stamp_ns = t_ns;
    s.accel_mps2 = Vec3(1.0 + n(rng), 0.5 * n(rng), 9.81 + n(rng));
    s.gyro_radps = Vec3(0.1 * n(rng), 0.1 * n(rng), 0.3 + 0.1 * n(rng));
    ASSERT_TRUE(b.Add(s));
    t_ns += SecondsToNs(0.0025) + static_cast<int64_t>(20000.0 * n(rng));
  }
  ImuNoiseParams noise;
  const Vec3 ba(0.05, -0.02, 0.01), bg(0.002, -0.001, 0.003);
  const int64_t node_ns = StampOf(10.0) + SecondsToNs(0.0011);
  std::vector<int64_t> beams = {node_ns, node_ns + SecondsToNs(0.0007),
                                node_ns + SecondsToNs(0.013), node_ns + SecondsToNs(0.013),
                                node_ns + SecondsToNs(0.0377)};
  int64_t on_sample = 0;
  ASSERT_TRUE(b.LastStampAtOrBefore(node_ns + SecondsToNs(0.06), &on_sample));
  beams.push_back(on_sample);
  beams.push_back(on_sample + SecondsToNs(0.021));
  beams.push_back(b.back_ns() + SecondsToNs(0.01));  // past the buffered samples
  // Earlier than the one before: answered from the node.
  beams.push_back(node_ns + SecondsToNs(0.05));
  auto max_rel = [](const auto& a, const auto& e) {
    return (a - e).cwiseAbs().maxCoeff() / std::max(1e-300, e.cwiseAbs().maxCoeff());
  };
  ImuPartialPreintegrator shared(b, node_ns, ba, bg, noise);
  double previous_dv = 0.0;
  int distinct = 0;
  for (int64_t beam_ns : beams) {
    const ImuPartialDelta got = shared.To(beam_ns);
    ImuPreintegration fresh(ba, bg, noise);
    b.Segments(node_ns, beam_ns,
               [&fresh](const Vec3& a, const Vec3& w, double dt) { fresh.Integrate(a, w, dt); });
    const ImuPartialDelta want = ImuPartialDelta::From(fresh);
    SCOPED_TRACE(beam_ns - node_ns);
    EXPECT_NEAR(got.dt_s, want.dt_s, 1e-12);
    EXPECT_LE(max_rel(got.dR, want.dR), 1e-12);
    EXPECT_LE((got.dv - want.dv).cwiseAbs().maxCoeff(), 1e-12);
    if (beam_ns != node_ns) {
      EXPECT_LE(max_rel(got.dR_dbg, want.dR_dbg), 1e-12);
      EXPECT_LE(max_rel(got.dv_dba, want.dv_dba), 1e-12);
      EXPECT_LE(max_rel(got.dv_dbg, want.dv_dbg), 1e-12);
      EXPECT_LE(max_rel(got.cov_rot_vel, want.cov_rot_vel), 1e-12);
    }
    EXPECT_EQ(got.ba_lin, ba);
    EXPECT_EQ(got.bg_lin, bg);
    if (want.dv.norm() != previous_dv) ++distinct;
    previous_dv = want.dv.norm();
  }
  EXPECT_GE(distinct, 6);
}

TEST(StatePropagator, FollowsAnalyticDriveAndGrowsCovariance) {
  const VehicleParams v = smoother_test::TestVehicle();
  smoother_test::DriveSpec spec;
  spec.rest_s = 0.0;
  smoother_test::AnalyticDrive drive(spec);
  smoother_test::NoiseSpec noise;
  noise.accel_sigma_mps2 = noise.gyro_sigma_radps = 0.0;
  noise.accel_bias_mps2.setZero();
  noise.gyro_bias_radps.setZero();
  auto d = smoother_test::Generate(drive, v, noise, 6.0, 1);
  StatePropagator p(v.imu);
  EstimatorState s;
  const auto& t0 = d.truth[400];  // 1 s
  s.stamp_ns = d.imu[400].stamp_ns;
  s.T_world_imu = t0.T_world_imu;
  s.v_world_mps = t0.v_world;
  s.pose_covariance_rot_pos = Mat6::Identity() * 1e-6;
  s.velocity_covariance_world = Mat3::Identity() * 1e-4;
  p.Reset(s);
  SmootherImuBuffer b;
  for (const auto& x : d.imu) b.Add(x);
  b.Segments(d.imu[400].stamp_ns, d.imu[800].stamp_ns,
             [&](const Vec3& a, const Vec3& w, double dt) { p.Integrate(a, w, dt); });
  const auto& t1 = d.truth[800];  // 2 s
  const EstimatorState r = p.state();
  EXPECT_LT((r.v_world_mps - t1.v_world).norm(), 5e-3);
  EXPECT_LT((r.T_world_imu.p - t1.T_world_imu.p).norm(), 5e-3);
  EXPECT_LT(LogSO3(t1.T_world_imu.R.transpose() * r.T_world_imu.R).norm(), 1e-4);
  // Velocity variance grew by at least the initial one plus the tilt coupling.
  EXPECT_GT(r.velocity_covariance_world.trace(), s.velocity_covariance_world.trace());
  const double pos_var_before = s.pose_covariance_rot_pos.bottomRightCorner<3, 3>().trace();
  const double pos_var_after = r.pose_covariance_rot_pos.bottomRightCorner<3, 3>().trace();
  EXPECT_GT(pos_var_after, pos_var_before + 2.0 * 1e-4);
}

TEST(SmootherParams, DefaultsValidAndBadValuesNamed) {
  SmootherParams p;
  EXPECT_TRUE(p.Validate().ok) << p.Validate().reason;
  p.lag_s = 0.05;
  EXPECT_NE(p.Validate().reason.find("lag_s"), std::string::npos);
  p = SmootherParams{};
  p.standstill.window_s = -1;
  EXPECT_NE(p.Validate().reason.find("standstill.window_s"), std::string::npos);
  p = SmootherParams{};
  p.prior_accel_bias_sigma_mps2 = 0;
  EXPECT_NE(p.Validate().reason.find("prior.accel_bias_sigma_mps2"), std::string::npos);
}

TEST(EstimationYaml, RoundTripOfTheShippedConfig) {
  const auto file = config::ParamReader::FromFile(std::string(ROAMER_CONFIG_DIR) + "/fusion_smoother.yaml");
  const auto r = file.Child("smoother");
  const SmootherParams p = config::LoadSmoother(r);
  // The shipped file states the in-class defaults: the two must not drift apart.
  const SmootherParams d;
  EXPECT_EQ(p.mode, d.mode);
  EXPECT_EQ(p.radar_factor, d.radar_factor);
  EXPECT_EQ(p.node_policy, d.node_policy);
  EXPECT_EQ(p.linear_solver, d.linear_solver);
  EXPECT_DOUBLE_EQ(p.relinearize_threshold, d.relinearize_threshold);
  EXPECT_DOUBLE_EQ(p.lag_s, d.lag_s);
  EXPECT_DOUBLE_EQ(p.node_period_s, d.node_period_s);
  EXPECT_EQ(p.max_iterations, d.max_iterations);
  EXPECT_DOUBLE_EQ(p.radar_sigma_mps, d.radar_sigma_mps);
  EXPECT_DOUBLE_EQ(p.prior_gyro_bias_sigma_radps, d.prior_gyro_bias_sigma_radps);
  EXPECT_DOUBLE_EQ(p.standstill.zero_velocity_sigma_mps, d.standstill.zero_velocity_sigma_mps);
  EXPECT_DOUBLE_EQ(p.init.duration_s, d.init.duration_s);
  // Degradation: off in the library (deterministic), on in the service's file; the rest equal.
  EXPECT_FALSE(d.degradation.enabled);
  EXPECT_TRUE(p.degradation.enabled);
  EXPECT_DOUBLE_EQ(p.degradation.solve_budget_s, d.degradation.solve_budget_s);
  EXPECT_EQ(p.degradation.max_backlog, d.degradation.max_backlog);
  EXPECT_DOUBLE_EQ(p.degradation.max_behind_s, d.degradation.max_behind_s);
  EXPECT_DOUBLE_EQ(p.degradation.raise_after_s, d.degradation.raise_after_s);
  EXPECT_DOUBLE_EQ(p.degradation.lower_after_s, d.degradation.lower_after_s);
  EXPECT_EQ(p.degradation.reduced_iterations, d.degradation.reduced_iterations);
  EXPECT_EQ(p.degradation.solve_every_nodes, d.degradation.solve_every_nodes);
  EXPECT_EQ(p.degradation.radar_keep_one_in, d.degradation.radar_keep_one_in);
  // Every key of SmootherParams is stated in the shipped file (none fell back to a default).
  for (const auto& [key, value] : r.Effective()) {
    if (key.rfind("smoother.", 0) == 0) {
      EXPECT_EQ(value.find("(default)"), std::string::npos) << key;
    }
  }
}

TEST(EstimationYaml, ValuesAreRead) {
  const auto r = config::ParamReader::FromString(
      "mode: RI\nradar_factor: forward\nnode_policy: per_imu\nlag_s: 2.5\nmax_iterations: 7\n"
      "linear_solver: sparse_normal_cholesky\nprior: {yaw_sigma_rad: 0.01}\n"
      "standstill: {enabled: false}\ninit: {duration_s: 0.5}\n"
      "degradation: {enabled: true, max_backlog: 50, solve_every_nodes: 4}\n",
      "fixture");
  const SmootherParams p = config::LoadSmoother(r);
  EXPECT_EQ(p.mode, FusionMode::kRI);
  EXPECT_EQ(p.radar_factor, RadarFactorType::kForward);
  EXPECT_EQ(p.node_policy, NodePolicy::kPerImu);
  EXPECT_EQ(p.linear_solver, LinearSolver::kSparseNormalCholesky);
  EXPECT_DOUBLE_EQ(p.lag_s, 2.5);
  EXPECT_EQ(p.max_iterations, 7);
  EXPECT_DOUBLE_EQ(p.prior_yaw_sigma_rad, 0.01);
  EXPECT_FALSE(p.standstill.enabled);
  EXPECT_DOUBLE_EQ(p.init.duration_s, 0.5);
  EXPECT_TRUE(p.degradation.enabled);
  EXPECT_EQ(p.degradation.max_backlog, 50u);
  EXPECT_EQ(p.degradation.solve_every_nodes, 4);
  EXPECT_NO_THROW(r.Finish());
}

TEST(EstimationYaml, BadFilesNameTheKey) {
  auto expect_error = [](const std::string& yaml, const std::string& key) {
    const auto r = config::ParamReader::FromString(yaml, "fixture");
    try {
      config::LoadSmoother(r);
      r.Finish();
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("mode: XYZ\n", "mode");
  expect_error("lag_s: abc\n", "lag_s");
  expect_error("lag_s: 0.01\n", "lag_s");
  expect_error("prior: {gyro_bias_sigma_radps: -1}\n", "prior.gyro_bias_sigma_radps");
  expect_error("standstill: {windw_s: 1}\n", "windw_s");  // unknown key (typo)
  expect_error("degradation: {radar_keep_one_in: 1}\n", "degradation.radar_keep_one_in");
  expect_error("degradation: {max_behind_s: 0}\n", "degradation.max_behind_s");
}

TEST(EstimateWriter, WritesTumAndCsv) {
  const std::string tum = ::testing::TempDir() + "/est.tum", csv = ::testing::TempDir() + "/est.csv";
  EstimateWriter w;
  ASSERT_TRUE(w.Open(tum, csv).ok);
  EstimatorState s;
  s.stamp_ns = 1'500'000'000;
  s.T_world_imu.R = FromRollPitchYaw(0, 0, M_PI / 2);
  s.T_world_imu.p = Vec3(1, 2, 3);
  s.v_world_mps = Vec3(0, 5, 0);  // yawed 90°: forward in body
  s.gyro_bias_radps = Vec3(0.001, 0, 0);
  s.mode = OutputMode::kLRI;
  w.Write(s);
  ASSERT_TRUE(w.Close().ok);
  auto poses = formats::ReadTumFile(tum);
  ASSERT_TRUE(poses);
  ASSERT_EQ(poses->size(), 1u);
  EXPECT_EQ((*poses)[0].stamp_ns, s.stamp_ns);
  EXPECT_LT(((*poses)[0].pose.p - s.T_world_imu.p).norm(), 1e-6);
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, kEstimateCsvHeader);
  EXPECT_EQ(row.substr(0, 12), "1.500000000,");
  EXPECT_NE(row.find(",5.000000,"), std::string::npos) << row;  // v_fwd
  EXPECT_NE(row.find("LRI"), std::string::npos);
  EXPECT_FALSE(w.Open("/nonexistent-dir/x.tum", "").ok);
}

}  // namespace
}  // namespace roamer::estimation
