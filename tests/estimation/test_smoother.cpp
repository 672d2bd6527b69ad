// The fixed-lag smoother on its own synthetic drives (no simulator): GIVEN a drive and a mode,
// WHEN the measurement stream is fed in arrival order, THEN the estimate stays within bounds
// measured on these fixed seeds (the margins are stated next to each bound).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "harness.h"
#include "roamer/estimation/smoother.h"

namespace roamer::smoother_test {
namespace {

using estimation::EstimatorState;
using estimation::FixedLagSmoother;
using estimation::FusionMode;
using estimation::OutputMode;
using estimation::RadarFactorType;
using estimation::SmootherParams;
using estimation::LinearSolver;

struct Fixture {
  VehicleParams vehicle = TestVehicle();
  NoiseSpec noise;
  DriveSpec spec;
};

SmootherParams ParamsFor(FusionMode mode, RadarFactorType radar = RadarFactorType::kRadial) {
  SmootherParams p = SyntheticDriveParams(mode);
  p.radar_factor = radar;
  return p;
}

void Print(const char* name, const ErrorStats& e) {
  std::printf("[%s] v_body_rmse %.4f (world %.4f) fwd %.4f lat %.4f vert %.4f | lat_max %.4f v_max %.4f | pos_final %.3f pos_max %.3f rot_max %.3f deg (%d)\n",
              name, e.v_body_rmse, e.v_world_rmse, e.v_fwd_rmse, e.v_lat_rmse, e.v_vert_rmse, e.v_lat_max,
              e.v_world_max, e.pos_final, e.pos_max, e.rot_max_deg, e.samples);
}

struct DriveRun {
  SyntheticData data;
  RunResult result;
  ErrorStats err;
  estimation::SmootherCounters counters;
};

DriveRun RunDrive(const SmootherParams& p, double duration_s, uint32_t seed,
                  const RunOptions& opt = {}, double lidar_latency_s = 0.08,
                  double radar_latency_s = 0.02, double score_from_s = 8.0) {
  Fixture f;
  DriveRun r;
  r.data = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, duration_s, seed);
  FixedLagSmoother s(p, f.vehicle);
  r.result = RunStream(s, MakeStream(r.data, lidar_latency_s, radar_latency_s), opt);
  r.counters = s.counters();
  EXPECT_FALSE(r.result.states.empty());
  if (r.result.states.empty()) return r;
  const Alignment a = AlignAt(r.result.states.front(), TruthAt(r.data, r.result.states.front().stamp_ns));
  r.err = Score(r.result.states, r.data, a, score_from_s, duration_s);
  return r;
}

// ---------------------------------------------------------------------------------------------

TEST(FixedLagSmoother, InitialisesFromRestAndReportsIt) {
  Fixture f;
  f.spec.tilt_rpy_rad = Vec3(0.03, -0.02, 0.0);
  auto d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, 1.8, 11);
  FixedLagSmoother s(ParamsFor(FusionMode::kLRI), f.vehicle);
  EXPECT_FALSE(s.initialised());
  EXPECT_NE(s.InitialisationStatus().find("standstill"), std::string::npos);
  auto r = RunStream(s, MakeStream(d, 0.08, 0.02));
  ASSERT_TRUE(s.initialised());
  ASSERT_FALSE(r.states.empty());
  // Initialised ~1 s in (the rest segment), at rest.
  EXPECT_NEAR(TimeOf(r.states.front().stamp_ns), 1.0, 0.05);
  const EstimatorState st = *s.LatestState();
  const TruthSample& tr = TruthAt(d, st.stamp_ns);
  const Vec3 rpy_e = RollPitchYaw(st.T_world_imu.R), rpy_t = RollPitchYaw(tr.T_world_imu.R);
  // Roll/pitch absorb the accel bias (1e-2 m/s² → 1e-3 rad): 3e-3 rad bound.
  EXPECT_NEAR(rpy_e.x(), rpy_t.x(), 3e-3);
  EXPECT_NEAR(rpy_e.y(), rpy_t.y(), 3e-3);
  EXPECT_LT((st.gyro_bias_radps - f.noise.gyro_bias_radps).norm(), 5e-4);
  EXPECT_NEAR(st.gravity_mps2, f.noise.gravity_mps2, 0.02);
  EXPECT_LT(st.v_world_mps.norm(), 0.01);
  EXPECT_TRUE(st.flags & estimation::kFlagStandstill);
  EXPECT_EQ(st.mode, OutputMode::kLRI);
}

// GIVEN 20 s at rest WHEN fused (LRI and IMU-only-standstill) THEN the estimate does not drift;
// without the standstill factors the same data drifts (the test can fail).
TEST(FixedLagSmoother, StandstillKeepsTheEstimateStill) {
  Fixture f;
  f.spec.rest_s = 100.0;  // never moves
  auto d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, 20.0, 12);
  for (bool standstill : {true, false}) {
    // LI mode with no LiDAR delivered: standstill from the IMU alone (no radar to require).
    SmootherParams p = ParamsFor(FusionMode::kLI);
    p.standstill.enabled = standstill;
    FixedLagSmoother s(p, f.vehicle);
    // IMU only: the worst case for drift.
    auto stream = MakeStream(d, 0.08, 0.02);
    RunOptions opt;
    opt.hook = [](const StreamItem& it) { return it.kind == StreamItem::kImu; };
    auto r = RunStream(s, stream, opt);
    ASSERT_FALSE(r.states.empty());
    const EstimatorState& first = r.states.front();
    const EstimatorState& last = r.states.back();
    const double drift = (last.T_world_imu.p - first.T_world_imu.p).norm();
    std::printf("standstill=%d drift %.4f m, |v| %.4f m/s, standstill nodes %lu\n", standstill,
                drift, last.v_world_mps.norm(),
                static_cast<unsigned long>(s.counters().standstill_nodes));
    if (standstill) {
      EXPECT_LT(drift, 0.01);
      EXPECT_LT(last.v_world_mps.norm(), 0.01);
      EXPECT_GT(s.counters().standstill_nodes, 150u);
      EXPECT_TRUE(last.flags & estimation::kFlagStandstill);
    } else {
      EXPECT_GT(drift, 0.05);  // IMU-only dead reckoning with a bias prior only
    }
  }
}

// GIVEN an LI drive in which 40 IMU samples arrive clipped (flagged, at the int16 limits) and
// every LiDAR scan arrives twice, from a second source, once conflicting (twice the motion)
// WHEN fed THEN the clipped samples stay out of the preintegration and each interval is fused
// once (counted by reason), and the estimate matches the clean run's.
TEST(FixedLagSmoother, ClippedImuAndDuplicatedLidarAreKeptOut) {
  const SmootherParams p = ParamsFor(FusionMode::kLI);
  auto clean = RunDrive(p, 20.0, 27);
  Fixture f;
  auto d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, 20.0, 27);
  FixedLagSmoother s(p, f.vehicle);
  int ki = 0;
  RunOptions opt;
  opt.hook = [&](const StreamItem& it) {
    if (it.kind == StreamItem::kImu && ++ki % 50 == 0 && ki <= 2000 && ki > 1000) {
      ImuSample clipped = it.imu;
      clipped.gyro_radps.z() = 32767.0 / 512.0;  // 0x7FFF: 64 rad/s
      clipped.accel_mps2.x() = -32768.0 / 256.0;
      clipped.status |= (1u << 13) | (1u << 8);
      s.AddImu(clipped);
      return false;
    }
    if (it.kind == StreamItem::kLidar) {
      s.AddLidar(it.lidar);
      LidarOdometryMeasurement other = it.lidar;
      other.T_prev_curr.p *= 2.0;
      other.seq += 100000;
      s.AddLidar(other);
      return false;
    }
    return true;
  };
  auto r = RunStream(s, MakeStream(d, 0.08, 0.02), opt);
  const auto& c = s.counters();
  EXPECT_EQ(c.imu_dropped_clipped, 20u);
  EXPECT_EQ(c.lidar_dropped_overlap, clean.counters.lidar_used);
  EXPECT_EQ(c.lidar_used, clean.counters.lidar_used);
  ASSERT_FALSE(r.states.empty());
  const Alignment a = AlignAt(r.states.front(), TruthAt(d, r.states.front().stamp_ns));
  const ErrorStats e = Score(r.states, d, a, 8.0, 20.0);
  Print("LI clean", clean.err);
  Print("LI clipped IMU + duplicated LiDAR", e);
  // 20 dropped samples of 8000 change the preintegration by a sample's worth each: the error
  // stays that of the clean run within 20 % + 5 mm/s.
  EXPECT_LT(e.v_body_rmse, 1.2 * clean.err.v_body_rmse + 0.005);
  EXPECT_LT(e.pos_max, 1.2 * clean.err.pos_max + 0.05);
}

TEST(FixedLagSmoother, DriveLRI) {
  auto r = RunDrive(ParamsFor(FusionMode::kLRI), 40.0, 21);
  Print("LRI", r.err);
  // Measured 0.0159 / 0.0323 / 0.17° (seed 21): bounds ~2x.
  EXPECT_LT(r.err.v_body_rmse, 0.03);
  EXPECT_LT(r.err.v_body_max, 0.08);
  EXPECT_LT(r.err.rot_max_deg, 0.5);
  EXPECT_GT(r.counters.lidar_used, 350u);
  EXPECT_GT(r.counters.radar_used, 2000u);
  EXPECT_GT(r.counters.nodes_marginalised, 300u);
  EXPECT_EQ(r.counters.lidar_too_old_dropped, 0u);
  EXPECT_EQ(r.result.states.back().mode, OutputMode::kLRI);
}

TEST(FixedLagSmoother, DriveLI) {
  auto r = RunDrive(ParamsFor(FusionMode::kLI), 40.0, 21);
  Print("LI", r.err);
  // Measured 0.0214 / 0.39°.
  EXPECT_LT(r.err.v_body_rmse, 0.04);
  EXPECT_LT(r.err.rot_max_deg, 1.0);
  EXPECT_EQ(r.counters.radar_used, 0u);
  EXPECT_EQ(r.result.states.back().mode, OutputMode::kLI);
}

TEST(FixedLagSmoother, DriveRI) {
  auto r = RunDrive(ParamsFor(FusionMode::kRI), 40.0, 21);
  Print("RI", r.err);
  // Measured 0.096 (fwd 0.011, lat 0.011, vert 0.095). Vertical velocity is weakly observable in
  // RI: the beams' elevation is within a few degrees of the horizon and no sensor sees height.
  // (Before the gauge anchor the prior's spurious absolute-height information held it at 0.043.)
  EXPECT_LT(r.err.v_body_rmse, 0.13);
  EXPECT_LT(r.err.v_fwd_rmse, 0.03);
  EXPECT_LT(r.err.v_lat_rmse, 0.03);
  EXPECT_EQ(r.counters.lidar_used, 0u);
  EXPECT_EQ(r.result.states.back().mode, OutputMode::kRI);
}

// The paper's robustness experiment on the synthetic drive: LiDAR withheld in [20, 40] s.
TEST(FixedLagSmoother, LidarDropoutLRIKeepsVelocityLIDegrades) {
  RunOptions opt;
  opt.lidar_dropout_from_s = 20.0;
  opt.lidar_dropout_to_s = 40.0;
  auto lri = RunDrive(ParamsFor(FusionMode::kLRI), 50.0, 22, opt);
  auto li = RunDrive(ParamsFor(FusionMode::kLI), 50.0, 22, opt);
  Fixture f;
  const Alignment a_lri = AlignAt(lri.result.states.front(), TruthAt(lri.data, lri.result.states.front().stamp_ns));
  const Alignment a_li = AlignAt(li.result.states.front(), TruthAt(li.data, li.result.states.front().stamp_ns));
  const ErrorStats lri_in = Score(lri.result.states, lri.data, a_lri, 20.0, 40.0);
  const ErrorStats li_in = Score(li.result.states, li.data, a_li, 20.0, 40.0);
  const ErrorStats lri_before = Score(lri.result.states, lri.data, a_lri, 8.0, 20.0);
  Print("LRI before dropout", lri_before);
  Print("LRI in dropout", lri_in);
  Print("LI in dropout", li_in);
  // Measured (LiDAR Huber 3.55σ): LRI 0.0248 before, 0.0391 in the dropout (fwd 0.0050); LI
  // 0.1158 (fwd 0.0639). With the former 1σ Huber LI entered the dropout worse (0.2468, fwd
  // 0.208), hence the smaller LI/LRI body ratio now (3.0x); forward stays > 12x.
  EXPECT_LT(lri_in.v_fwd_rmse, 0.02);
  EXPECT_LT(lri_in.v_body_rmse, 2.0 * lri_before.v_body_rmse + 0.01);
  EXPECT_GT(li_in.v_body_rmse, 2.0 * lri_in.v_body_rmse);
  EXPECT_GT(li_in.v_fwd_rmse, 10.0 * lri_in.v_fwd_rmse);
  // The mode reported during the dropout says RI / IMU only.
  bool saw_ri = false, saw_imu = false;
  for (const auto& s : lri.result.states) saw_ri |= s.mode == OutputMode::kRI;
  for (const auto& s : li.result.states) saw_imu |= s.mode == OutputMode::kImuOnly;
  EXPECT_TRUE(saw_ri);
  EXPECT_TRUE(saw_imu);
}

// The paper's stated limitation: RI with forward-only factors leaves lateral velocity unobserved.
TEST(FixedLagSmoother, RadialFactorsBoundLateralVelocityForwardOnlyDrifts) {
  auto radial = RunDrive(ParamsFor(FusionMode::kRI, RadarFactorType::kRadial), 40.0, 23);
  auto fwd = RunDrive(ParamsFor(FusionMode::kRI, RadarFactorType::kForward), 40.0, 23);
  Print("RI radial", radial.err);
  Print("RI forward", fwd.err);
  // Measured: lateral RMSE radial 0.0113, forward-only 0.0740.
  EXPECT_LT(radial.err.v_lat_rmse, 0.025);
  EXPECT_GT(fwd.err.v_lat_rmse, 3.0 * radial.err.v_lat_rmse);
}

// Marginalisation: the estimate with a 1.5 s lag stays close to the same run with a lag that
// never marginalises during the scored part's neighbourhood, and consecutive outputs never jump.
TEST(FixedLagSmoother, MarginalisationIsConsistentAndSlidingDoesNotJump) {
  SmootherParams p = ParamsFor(FusionMode::kLRI);
  auto r = RunDrive(p, 30.0, 24);
  double max_jump = 0.0;
  for (size_t i = 1; i < r.result.states.size(); ++i) {
    const auto& a = r.result.states[i - 1];
    const auto& b = r.result.states[i];
    const double dt = (b.stamp_ns - a.stamp_ns) * 1e-9;
    // Position change beyond what the velocity explains.
    const Vec3 pred = a.T_world_imu.p + a.v_world_mps * dt;
    max_jump = std::max(max_jump, (b.T_world_imu.p - pred).norm());
  }
  std::printf("max position jump between consecutive IMU-rate outputs: %.4f m\n", max_jump);
  EXPECT_LT(max_jump, 0.03);
  SmootherParams q = p;
  q.lag_s = 3.0;
  auto r4 = RunDrive(q, 30.0, 24);
  Print("lag 1.5", r.err);
  Print("lag 3.0", r4.err);
  EXPECT_LT(r.err.v_body_rmse, 1.3 * r4.err.v_body_rmse + 0.005);
  EXPECT_GT(r.counters.nodes_marginalised, 200u);
}

TEST(FixedLagSmoother, LateMeasurementsInsertedTooOldDropped) {
  // LiDAR arriving 0.6 s late: inside the 1.5 s window → inserted between existing nodes.
  auto late = RunDrive(ParamsFor(FusionMode::kLI), 25.0, 25, {}, 0.6, 0.02);
  Print("LI, LiDAR 0.6 s late", late.err);
  EXPECT_GT(late.counters.lidar_late_inserted, 150u);
  EXPECT_EQ(late.counters.lidar_too_old_dropped, 0u);
  EXPECT_LT(late.err.v_body_rmse, 0.08);  // measured 0.0481 (the newest 0.6 s rest on IMU)
  // LiDAR arriving 2.5 s late: older than the window → dropped and counted, none used.
  auto old = RunDrive(ParamsFor(FusionMode::kLRI), 15.0, 25, {}, 2.5, 0.02);
  EXPECT_GT(old.counters.lidar_too_old_dropped, 80u);
  EXPECT_GT(old.counters.before_init_dropped, 0u);
  EXPECT_EQ(old.counters.lidar_used, 0u);
  // Radar beams 0.5 s late are still used.
  auto rl = RunDrive(ParamsFor(FusionMode::kRI), 15.0, 25, {}, 0.08, 0.5);
  EXPECT_GT(rl.counters.radar_late_inserted, 500u);
  EXPECT_EQ(rl.counters.radar_too_old_dropped, 0u);
}

TEST(FixedLagSmoother, BadInputIsCountedNotFatal) {
  Fixture f;
  auto d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, 6.0, 26);
  FixedLagSmoother s(ParamsFor(FusionMode::kLRI), f.vehicle);
  auto stream = MakeStream(d, 0.08, 0.02);
  int ki = 0, kl = 0, kr = 0;
  RunOptions opt;
  opt.hook = [&](const StreamItem& it) {
    if (it.kind == StreamItem::kImu && ++ki % 97 == 0) {
      ImuSample bad = it.imu;
      bad.gyro_radps.y() = std::nan("");
      s.AddImu(bad);
      s.AddImu(it.imu);
      s.AddImu(it.imu);  // duplicate
      return false;
    }
    if (it.kind == StreamItem::kLidar && ++kl % 7 == 0) {
      LidarOdometryMeasurement m = it.lidar;
      m.stamp_prev_ns = m.stamp_ns;  // zero interval
      s.AddLidar(m);
    }
    if (it.kind == StreamItem::kRadar && ++kr % 53 == 0) {
      RadarVelocityMeasurement m = it.radar;
      m.radial_speed_mps = std::numeric_limits<double>::infinity();
      s.AddRadar(m);
      m.valid = false;
      s.AddRadar(m);
    }
    return true;
  };
  auto r = RunStream(s, stream, opt);
  const auto& c = s.counters();
  EXPECT_GT(c.imu_dropped_invalid, 0u);
  EXPECT_GT(c.imu_dropped_out_of_order, 0u);
  EXPECT_GT(c.lidar_invalid, 0u);
  EXPECT_GT(c.radar_invalid, 0u);
  EXPECT_GT(c.radar_not_valid, 0u);
  ASSERT_TRUE(s.LatestState().has_value());
  const EstimatorState st = *s.LatestState();
  EXPECT_TRUE(st.T_world_imu.p.allFinite() && st.v_world_mps.allFinite());
  EXPECT_LT((st.v_world_mps.norm() - TruthAt(d, st.stamp_ns).v_world.norm()), 0.2);
}

// Restart in motion without any prior (no state backup): the radar + IMU initialise it while
// driving; LI cannot (no radar) and says it waits for a standstill.
TEST(FixedLagSmoother, InMotionInitialisationFromRadarWithoutPrior) {
  Fixture f;
  auto d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, 30.0, 31);
  FixedLagSmoother s(ParamsFor(FusionMode::kLRI), f.vehicle);
  RunOptions opt;
  opt.start_s = 15.0;
  auto r = RunStream(s, MakeStream(d, 0.08, 0.02), opt);
  ASSERT_TRUE(s.initialised()) << s.InitialisationStatus();
  ASSERT_FALSE(r.states.empty());
  const double t_first = TimeOf(r.states.front().stamp_ns);
  EXPECT_LT(t_first, 16.5);  // window 0.6 s after the start (plus the first sweep)
  EXPECT_TRUE(r.states.front().flags & estimation::kFlagInMotionInit);
  EXPECT_FALSE(r.states.front().flags & estimation::kFlagRestartedFromPrior);
  EXPECT_EQ(s.counters().standstill_nodes, 0u);
  // A new frame: yaw and position are its own; velocity in the body frame and tilt are comparable.
  const Alignment a = AlignAt(r.states.front(), TruthAt(d, r.states.front().stamp_ns));
  const ErrorStats first = Score(r.states, d, a, t_first, t_first + 1.0);
  const ErrorStats after = Score(r.states, d, a, t_first + 2.0, 30.0);
  Print("in-motion init, first second", first);
  Print("in-motion init, after", after);
  EXPECT_LT(first.v_body_rmse, 0.25);
  EXPECT_LT(after.v_body_rmse, 0.06);

  FixedLagSmoother li(ParamsFor(FusionMode::kLI), f.vehicle);
  RunOptions opt_li;
  opt_li.start_s = 15.0;
  opt_li.stop_s = 20.0;
  RunStream(li, MakeStream(d, 0.08, 0.02), opt_li);
  EXPECT_FALSE(li.initialised());
  EXPECT_NE(li.InitialisationStatus().find("waiting for a standstill"), std::string::npos);
  EXPECT_EQ(li.InitialisationStatus().find("in-motion"), std::string::npos);
}

// Restart in motion: a new smoother given the truth state at 20 s (inflated covariance, as the
// supervisor's last State would be) converges without any standstill.
TEST(FixedLagSmoother, RestartFromPriorInMotionConverges) {
  Fixture f;
  auto d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, 35.0, 27);
  FixedLagSmoother s(ParamsFor(FusionMode::kLRI), f.vehicle);
  const TruthSample& tr = TruthAt(d, StampOf(20.0));
  EstimatorState prior;
  prior.stamp_ns = StampOf(20.0);
  // A slightly wrong prior (as a last State would be): 0.3 m, 0.15 m/s, 0.5° yaw off.
  prior.T_world_imu.R = tr.T_world_imu.R * ExpSO3(Vec3(0, 0, 0.5 * M_PI / 180));
  prior.T_world_imu.p = tr.T_world_imu.p + Vec3(0.3, -0.2, 0.0);
  prior.v_world_mps = tr.v_world + Vec3(0.15, -0.1, 0.0);
  prior.gyro_bias_radps = f.noise.gyro_bias_radps;
  prior.pose_covariance_rot_pos = Mat6::Identity() * 1e-4;
  prior.velocity_covariance_world = Mat3::Identity() * 0.01;
  ASSERT_TRUE(s.InitialiseFromState(prior));  // no IMU yet: pending
  EXPECT_FALSE(s.initialised());
  RunOptions opt;
  opt.start_s = 20.3;  // the restart takes 0.3 s: the first IMU sample is after the prior
  auto r = RunStream(s, MakeStream(d, 0.08, 0.02), opt);
  ASSERT_TRUE(s.initialised());
  EXPECT_EQ(s.counters().standstill_nodes, 0u);
  Alignment identity;
  const ErrorStats after = Score(r.states, d, identity, 23.0, 35.0);
  Print("restart", after);
  EXPECT_LT(after.v_body_rmse, 0.06);  // measured 0.0340 before the gauge anchor
  // Measured 1.19°: 0.5° of it is the prior's yaw error, which no sensor observes and the gauge
  // anchor keeps by design (the restarted smoother continues the old frame); the rest is the tilt
  // converging from the inflated prior.
  EXPECT_LT(after.rot_max_deg, 1.5);
  EXPECT_TRUE(r.states.front().flags & estimation::kFlagRestartedFromPrior);
  EXPECT_FALSE(s.InitialiseFromState(prior));  // already initialised
}

/// Two runs of the same drive with p give the same states bit for bit (and, with covariance, the
/// same velocity covariance).
void ExpectSameStatesTwice(const SmootherParams& p, bool covariance) {
  auto a = RunDrive(p, 12.0, 28);
  auto b = RunDrive(p, 12.0, 28);
  ASSERT_EQ(a.result.states.size(), b.result.states.size());
  for (size_t i = 0; i < a.result.states.size(); ++i) {
    ASSERT_EQ(a.result.states[i].T_world_imu.p, b.result.states[i].T_world_imu.p) << i;
    ASSERT_EQ(a.result.states[i].v_world_mps, b.result.states[i].v_world_mps) << i;
    if (covariance) {
      ASSERT_EQ(a.result.states[i].velocity_covariance_world, b.result.states[i].velocity_covariance_world) << i;
    }
  }
}

TEST(FixedLagSmoother, DeterministicGivenTheSameInputs) {
  ASSERT_NO_FATAL_FAILURE(ExpectSameStatesTwice(ParamsFor(FusionMode::kLRI), false));
}

// The block solve with its cache and the relinearisation threshold (which terms are evaluated
// depends only on the nodes' values) is as deterministic as the Ceres solve.
TEST(FixedLagSmoother, BlockSolveWithThresholdIsDeterministic) {
  SmootherParams p = ParamsFor(FusionMode::kLRI);
  p.linear_solver = LinearSolver::kBlockElimination;
  p.relinearize_threshold = 0.01;
  ASSERT_NO_FATAL_FAILURE(ExpectSameStatesTwice(p, true));
}

/// The block solve at relinearize_threshold tau against Ceres' sparse normal Cholesky on the same
/// drive: largest differences of the smoothed states and the work the block solve did.
struct VsCeres {
  double max_dp = 0.0, max_dv = 0.0, max_cov_rel = 0.0;
  double v_body_rmse_block = 0.0, v_body_rmse_ceres = 0.0;
  long linear = 0, evaluated = 0;
};

VsCeres BlockSolveAgainstCeres(double tau) {
  SmootherParams pb = ParamsFor(FusionMode::kLRI);
  pb.linear_solver = LinearSolver::kBlockElimination;
  pb.relinearize_threshold = tau;
  SmootherParams pc = pb;
  pc.linear_solver = LinearSolver::kSparseNormalCholesky;
  auto b = RunDrive(pb, 12.0, 28);
  auto c = RunDrive(pc, 12.0, 28);
  VsCeres out;
  EXPECT_EQ(b.result.smoothed.size(), c.result.smoothed.size());
  EXPECT_GT(b.result.smoothed.size(), 50u);
  const size_t n = std::min(b.result.smoothed.size(), c.result.smoothed.size());
  for (size_t i = 0; i < n; ++i) {
    const EstimatorState& sb = b.result.smoothed[i].state;
    const EstimatorState& sc = c.result.smoothed[i].state;
    EXPECT_EQ(sb.stamp_ns, sc.stamp_ns) << i;
    out.max_dp = std::max(out.max_dp, (sb.T_world_imu.p - sc.T_world_imu.p).norm());
    out.max_dv = std::max(out.max_dv, (sb.v_world_mps - sc.v_world_mps).norm());
    out.max_cov_rel = std::max(out.max_cov_rel, (sb.pose_covariance_rot_pos - sc.pose_covariance_rot_pos).norm() /
                                                    sc.pose_covariance_rot_pos.norm());
    out.linear += b.result.smoothed[i].work.terms_linear_model;
    out.evaluated += b.result.smoothed[i].work.terms_evaluated;
  }
  out.v_body_rmse_block = b.err.v_body_rmse;
  out.v_body_rmse_ceres = c.err.v_body_rmse;
  return out;
}

// The window's own solve (block_elimination) and Ceres' sparse normal Cholesky minimise the same
// cost with the same Levenberg-Marquardt rules from the same start: the trajectories agree to far
// below the estimate's error (not bit-equal: different summation orders), and the newest node's
// covariance from the elimination equals the one computed from the terms at the solution. Every
// moved term evaluated (relinearize_threshold 0): the same cost as Ceres minimises.
TEST(FixedLagSmoother, BlockEliminationMatchesCeres) {
  const VsCeres d = BlockSolveAgainstCeres(0.0);
  EXPECT_LT(d.max_dp, 1e-3);
  EXPECT_LT(d.max_dv, 1e-3);  // measured 2.4e-4 m/s; the velocity error itself is ~0.03 m/s
  EXPECT_LT(d.max_cov_rel, 1e-3);
  EXPECT_NEAR(d.v_body_rmse_block, d.v_body_rmse_ceres, 1e-4);
}

// With the relinearisation threshold (the default 0.01) the block solve adds most terms as their
// linear model about an older point (block_solver.h): not Ceres' cost any more, but close to it.
// Measured on this drive against Ceres: 2.7 mm largest position difference, 2.3 mm/s velocity,
// v_body RMSE 0.02212 against 0.02225 m/s.
TEST(FixedLagSmoother, RelinearizationThresholdStaysCloseToCeres) {
  const VsCeres d = BlockSolveAgainstCeres(0.01);
  std::printf("threshold 0.01 vs Ceres: max dp %.4f m, max dv %.4f m/s, terms by linear model %ld, evaluated %ld\n",
              d.max_dp, d.max_dv, d.linear, d.evaluated);
  EXPECT_GT(d.linear, 5 * d.evaluated);  // the model path carries most of the terms
  EXPECT_LT(d.max_dp, 1e-2);
  EXPECT_LT(d.max_dv, 1e-2);
  EXPECT_NEAR(d.v_body_rmse_block, d.v_body_rmse_ceres, 1e-3);
}

TEST(FixedLagSmoother, DegradedLidarIsWithheld) {
  Fixture f;
  auto d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, 25.0, 29);
  // Corrupt LiDAR in [12, 18] s: a frozen odometry (identity motion), as in dust.
  for (auto& m : d.lidar) {
    if (TimeOf(m.stamp_ns) >= 12.0 && TimeOf(m.stamp_ns) <= 18.0) m.T_prev_curr = Pose3::Identity();
  }
  auto stream = MakeStream(d, 0.08, 0.02);
  auto run = [&](bool tell) {
    FixedLagSmoother s(ParamsFor(FusionMode::kLRI), f.vehicle);
    RunOptions opt;
    bool flagged = false, cleared = false;
    opt.hook = [&](const StreamItem& it) {
      const double t = TimeOf(it.arrival_ns);
      if (tell && !flagged && t >= 12.0) {
        s.SetLidarDegraded(true, StampOf(11.95));
        flagged = true;
      }
      if (tell && !cleared && t >= 18.2) {
        s.SetLidarDegraded(false, StampOf(18.05));
        cleared = true;
      }
      return true;
    };
    auto r = RunStream(s, stream, opt);
    const Alignment a = AlignAt(r.states.front(), TruthAt(d, r.states.front().stamp_ns));
    return std::make_pair(Score(r.states, d, a, 12.0, 20.0), s.counters());
  };
  auto [told, c_told] = run(true);
  auto [blind, c_blind] = run(false);
  Print("degraded, withheld", told);
  Print("degraded, used", blind);
  EXPECT_GT(c_told.lidar_withheld, 50u);
  // Measured 0.0319 withheld; the frozen odometry used blindly measured 0.0319 too: with radar,
  // IMU and the Huber loss LRI shrugs off a frozen LiDAR on this drive, so no ratio is asserted.
  EXPECT_LT(told.v_body_rmse, 0.05);
  EXPECT_GT(c_blind.lidar_used, c_told.lidar_used + 50);
}

// Regression (default_s1 LI divergence after the LiDAR outlier at 77.75 s): GIVEN an LI drive
// whose LiDAR odometry has one pose jump (a single relative pose off by 0.5 m and 3°, as the
// simulator's outliers), WHEN fused with the default parameters, THEN the velocity after the
// outlier stays close to the same drive without it. With the old Huber scale of 1σ on the
// whitened 6-d residual norm (whose expected value for an inlier is ≈ √6 = 2.45σ) every inlier
// was down-weighted ~1/|r|; the outlier's pull raised all residuals, which lowered their weights
// further, and the estimate ran away from the LiDAR (default_s1: 6.55 vs 3.60 m/s).
TEST(FixedLagSmoother, LidarPoseOutlierDoesNotMakeLIDiverge) {
  const double duration_s = 40.0, outlier_s = 15.0;
  auto run = [&](bool outlier, double huber_scale) {
    Fixture f;
    SyntheticData d = Generate(AnalyticDrive(f.spec), f.vehicle, f.noise, duration_s, 26);
    int jumps = 0;
    if (outlier) {
      for (auto& m : d.lidar) {
        if (TimeOf(m.stamp_ns) >= outlier_s) {
          Vec6 xi;
          xi << 0.03, -0.02, 0.04, 0.35, -0.25, 0.2;  // [rot rad; trans m]
          m.T_prev_curr = m.T_prev_curr * ExpSE3(xi);
          ++jumps;
          break;
        }
      }
    }
    EXPECT_EQ(jumps, outlier ? 1 : 0);
    SmootherParams p = ParamsFor(FusionMode::kLI);
    if (huber_scale > 0.0) p.lidar_huber_scale = huber_scale;
    FixedLagSmoother s(p, f.vehicle);
    RunResult r = RunStream(s, MakeStream(d, 0.08, 0.02));
    EXPECT_FALSE(r.states.empty());
    if (r.states.empty()) return ErrorStats{};
    const Alignment a = AlignAt(r.states.front(), TruthAt(d, r.states.front().stamp_ns));
    return Score(r.states, d, a, outlier_s, duration_s);
  };
  const ErrorStats clean = run(false, -1.0);
  const ErrorStats with_outlier = run(true, -1.0);
  const ErrorStats old_scale = run(true, 1.0);  // the former default, for the record
  Print("LI, no outlier", clean);
  Print("LI, one LiDAR pose outlier", with_outlier);
  Print("LI, one outlier, Huber 1 sigma (old default)", old_scale);
  // Measured (seed 26, scored from the outlier on): default 3.55σ: v_body RMSE 0.0336, max
  // 0.0905, final position error 0.45 m (no outlier: 0.0328 / 0.0732 / 0.47 m). With the solver
  // converging (initial_trust_region_radius) the old 1σ scale no longer diverges either (0.0327,
  // max 0.071); before, it did (0.0574, max 0.108, 1.70 m), which is why 3.55σ was introduced.
  EXPECT_LT(with_outlier.v_body_rmse, 0.052);
  EXPECT_LT(with_outlier.v_body_max, 1.5 * clean.v_body_max);
  EXPECT_LT(with_outlier.pos_final, 1.3);
  EXPECT_LT(with_outlier.v_body_rmse, 1.2 * clean.v_body_rmse + 0.005);
}

}  // namespace
}  // namespace roamer::smoother_test
