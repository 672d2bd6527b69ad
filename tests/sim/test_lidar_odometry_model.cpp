// LiDAR odometry model: frame, noise-free exactness, relative-motion noise, drift, degradations.
#include <gtest/gtest.h>

#include <cmath>

#include "roamer/sim/lidar_odometry_model.h"
#include "sim_test_util.h"

namespace roamer::sim {
namespace {

std::vector<LidarOdometrySample> RunLio(const std::string& scenario, uint64_t seed, bool noise,
                                     const ScenarioParams* override_sc = nullptr) {
  const ScenarioParams sc = override_sc ? *override_sc : test::LoadScenario(scenario);
  const VehicleParams veh = test::LoadVehicle();
  auto d = Drive::Build(sc, veh, seed);
  EXPECT_TRUE(d) << d.reason;
  return LidarOdometryModel(*d, veh.T_imu_lidar, veh.lidar_rate_hz, sc.lidar, seed, noise).Generate();
}

TEST(LidarOdometryModel, NoiseFreeOutputIsTheTruthInTheOdometryFrame) {
  const ScenarioParams sc = test::LoadScenario("default");
  const VehicleParams veh = test::LoadVehicle();
  const Drive d = test::BuildDrive("default");
  const LidarOdometryModel m(d, veh.T_imu_lidar, veh.lidar_rate_hz, sc.lidar, 1, false);
  const auto s = m.Generate();
  ASSERT_GT(s.size(), 1000u);
  EXPECT_NEAR(s[1].t_s - s[0].t_s, 0.1, 1e-12);
  // Odometry origin = LiDAR pose at the first scan; it is not the world frame.
  EXPECT_LT(LogSE3(s[0].T_odom_lidar).norm(), 1e-12);
  const Pose3 T_wo = m.T_world_odom();
  const Pose3 T_wl0 = d.truth().At(s[0].t_s).T_world_imu * veh.T_imu_lidar;
  EXPECT_LT(LogSE3(T_wo.Inverse() * T_wl0).norm(), 1e-12);
  EXPECT_GT(LogSO3(T_wo.R).norm(), 1.0);  // yawed ~90° by the extrinsic
  double max_err = 0.0;
  for (const auto& x : s) {
    const Pose3 T_true = T_wo.Inverse() * d.truth().At(x.t_s).T_world_imu * veh.T_imu_lidar;
    max_err = std::max(max_err, LogSE3(T_true.Inverse() * x.T_odom_lidar).norm());
    EXPECT_GE(x.latency_s, sc.lidar.latency_mean_s - sc.lidar.latency_jitter_s);
    EXPECT_LE(x.latency_s, sc.lidar.latency_mean_s + sc.lidar.latency_jitter_s);
  }
  EXPECT_LT(max_err, 1e-9);
}

TEST(LidarOdometryModel, RelativeMotionErrorMatchesTheNoiseModel) {
  const ScenarioParams sc = test::LoadScenario("default");
  const auto s = RunLio("default", 1, true);
  // Per-step translation error per axis: jitter on both poses (√2 σ_j), the proportional step
  // noise, scale error × step. Compare the measured RMS with that prediction.
  double e2 = 0.0, pred2 = 0.0, r2 = 0.0;
  size_t n = 0;
  for (size_t k = 1; k < s.size(); ++k) {
    if (s[k].outlier) continue;
    const Pose3 d_true = s[k - 1].T_odom_lidar_true.Inverse() * s[k].T_odom_lidar_true;
    const Pose3 d_meas = s[k - 1].T_odom_lidar.Inverse() * s[k].T_odom_lidar;
    const Pose3 err = d_true.Inverse() * d_meas;
    const double step = d_true.p.norm();
    e2 += err.p.squaredNorm() / 3.0;
    r2 += LogSO3(err.R).squaredNorm() / 3.0;
    const double sj = sc.lidar.jitter_trans_m, sf = sc.lidar.step_trans_noise_frac * step;
    pred2 += 2 * sj * sj + sf * sf;
    ++n;
  }
  const double rms = std::sqrt(e2 / n), pred = std::sqrt(pred2 / n);
  const double rot_rms = std::sqrt(r2 / n);
  std::printf("LIO step error: translation %.4f m (model %.4f m), rotation %.5f rad (jitter %.5f)\n", rms, pred,
              rot_rms, sc.lidar.jitter_rot_rad);
  EXPECT_GT(rms, 0.8 * pred);
  EXPECT_LT(rms, 1.5 * pred);  // scale error and tilt add a little on top
  EXPECT_GT(rot_rms, 0.9 * std::sqrt(2.0) * sc.lidar.jitter_rot_rad);
  EXPECT_LT(rot_rms, 1.5 * std::sqrt(2.0) * sc.lidar.jitter_rot_rad);
}

TEST(LidarOdometryModel, DriftIsOrderOnePercentOfDistance) {
  // Over several seeds: end-point error relative to distance, outliers switched off.
  ScenarioParams sc = test::LoadScenario("default");
  sc.lidar.outlier_rate_per_s = 0.0;
  double sum = 0.0, max_rel = 0.0;
  const int seeds = 6;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto s = RunLio("default", seed, true, &sc);
    double dist = 0.0;
    for (size_t k = 1; k < s.size(); ++k) dist += (s[k].T_odom_lidar_true.p - s[k - 1].T_odom_lidar_true.p).norm();
    const double rel = (s.back().T_odom_lidar.p - s.back().T_odom_lidar_true.p).norm() / dist;
    sum += rel;
    max_rel = std::max(max_rel, rel);
  }
  std::printf("LIO end-point drift: mean %.2f %%, max %.2f %% of distance over %d seeds\n", 100 * sum / seeds,
              100 * max_rel, seeds);
  EXPECT_GT(sum / seeds, 0.002);
  EXPECT_LT(sum / seeds, 0.02);
  EXPECT_LT(max_rel, 0.04);
}

TEST(LidarOdometryModel, OutliersAreRareJumps) {
  ScenarioParams sc = test::LoadScenario("default");
  sc.lidar.outlier_rate_per_s = 0.05;
  const auto s = RunLio("default", 3, true, &sc);
  int outliers = 0;
  for (size_t k = 1; k < s.size(); ++k) {
    if (!s[k].outlier) continue;
    ++outliers;
    const Pose3 err = (s[k - 1].T_odom_lidar_true.Inverse() * s[k].T_odom_lidar_true).Inverse() *
                      (s[k - 1].T_odom_lidar.Inverse() * s[k].T_odom_lidar);
    EXPECT_GT(err.p.norm() + LogSO3(err.R).norm(), 0.05);
  }
  EXPECT_GE(outliers, 1);
  EXPECT_LE(outliers, 20);
}

TEST(LidarOdometryModel, UnderReportingInTheDegradedScenario) {
  const ScenarioParams sc = test::LoadScenario("lidar_degraded");
  const LidarDegradation& g = sc.lidar.degradations.at(0);
  const auto s = RunLio("lidar_degraded", 1, true);
  double meas = 0.0, truth = 0.0, meas_before = 0.0, truth_before = 0.0;
  size_t in_window = 0;
  for (size_t k = 1; k < s.size(); ++k) {
    const double dm = (s[k].T_odom_lidar.p - s[k - 1].T_odom_lidar.p).norm();
    const double dt = (s[k].T_odom_lidar_true.p - s[k - 1].T_odom_lidar_true.p).norm();
    if (s[k].t_s >= g.t_start_s + 0.2 && s[k].t_s < g.t_end_s) {
      meas += dm;
      truth += dt;
      ++in_window;
      EXPECT_TRUE(s[k].degraded);
    } else if (s[k].t_s >= g.t_start_s - 20.0 && s[k].t_s < g.t_start_s) {
      meas_before += dm;
      truth_before += dt;
    }
  }
  EXPECT_GE(in_window, 195u);  // still publishing at 10 Hz
  ASSERT_GT(truth, 150.0);      // the vehicle is moving fast there
  EXPECT_NEAR(meas / truth, g.scale, 0.05);
  EXPECT_NEAR(meas_before / truth_before, 1.0, 0.05);
}

TEST(LidarOdometryModel, FreezeSlideAndDropout) {
  ScenarioParams sc = test::LoadScenario("twisty");
  LidarDegradation f{"f", LidarDegradation::Kind::kFreeze, 20.0, 25.0};
  LidarDegradation sl{"s", LidarDegradation::Kind::kSlide, 40.0, 45.0};
  sl.slide_velocity_mps = Vec3(0.0, 1.0, 0.0);
  LidarDegradation dr{"d", LidarDegradation::Kind::kDropout, 60.0, 63.0};
  sc.lidar.degradations = {f, dr};
  const auto s = RunLio("twisty", 1, false, &sc);
  // The slide on its own (after a freeze the lost rotation would also turn later motion).
  ScenarioParams sc_slide = sc;
  sc_slide.lidar.degradations = {sl};
  const auto s_slide = RunLio("twisty", 1, false, &sc_slide);
  const LidarOdometrySample* frozen0 = nullptr;
  for (const auto& x : s) {
    EXPECT_FALSE(x.t_s >= 60.0 && x.t_s < 63.0) << "published during the dropout at " << x.t_s;
    if (x.t_s >= 20.0 && x.t_s < 25.0) {
      if (!frozen0) frozen0 = &x;
      EXPECT_LT((x.T_odom_lidar.p - frozen0->T_odom_lidar.p).norm(), 1e-12);
    }
  }
  // Slide: the reported pose moves 1 m/s × 5 s further along odometry y than the truth does.
  auto at_in = [](const std::vector<LidarOdometrySample>& v, double t) {
    for (const auto& x : v)
      if (std::abs(x.t_s - t) < 0.05) return x;
    return v.front();
  };
  auto at = [&](double t) { return at_in(s, t); };
  const LidarOdometrySample a = at_in(s_slide, 39.95);
  const LidarOdometrySample b = at_in(s_slide, 45.05);
  const Vec3 extra = (b.T_odom_lidar.p - a.T_odom_lidar.p) - (b.T_odom_lidar_true.p - a.T_odom_lidar_true.p);
  EXPECT_NEAR(extra.y(), 5.0, 0.15);
  // The freeze loses distance for good: the offset after it persists.
  const auto c = at(30.05);
  EXPECT_GT((c.T_odom_lidar.p - c.T_odom_lidar_true.p).norm(), 1.0);
}

}  // namespace
}  // namespace roamer::sim
