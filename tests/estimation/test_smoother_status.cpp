// The smoother's self-report (SmootherStatus, the fused/behind/degraded State flags) and its
// degradation on purpose, on the synthetic drives (fixed seeds). GIVEN a drive, WHEN a sensor
// misbehaves or the caller reports load, THEN the status says so and the estimate stays sound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.h"
#include "roamer/core/time.h"
#include "roamer/estimation/smoother.h"

namespace roamer::smoother_test {
namespace {

using estimation::DegradationLevel;
using estimation::EstimatorState;
using estimation::FixedLagSmoother;
using estimation::FusionMode;
using estimation::SmootherParams;
using estimation::SmootherStatus;

SmootherParams Params(FusionMode mode) { return SyntheticDriveParams(mode); }

struct Drive {
  VehicleParams vehicle = TestVehicle();
  SyntheticData data;
  std::vector<StreamItem> stream;
  explicit Drive(double duration_s, uint32_t seed) {
    data = Generate(AnalyticDrive(DriveSpec{}), vehicle, NoiseSpec{}, duration_s, seed);
    stream = MakeStream(data, 0.08, 0.02);
  }
};

TEST(SmootherStatus, GrossRadarOutlierRaisesItsRatioAndIsCountedRejected) {
  Drive d(14.0, 31);
  // GIVEN one beam at 12 s reading 3 m/s (60 σ) too fast
  bool injected = false;
  int64_t outlier_ns = 0;
  for (auto& it : d.stream) {
    if (!injected && it.kind == StreamItem::kRadar && it.radar.valid && TimeOf(it.radar.stamp_ns) > 12.0) {
      it.radar.radial_speed_mps += 3.0;
      it.radar.forward_speed_mps += 3.0;
      outlier_ns = it.radar.stamp_ns;
      injected = true;
    }
  }
  ASSERT_TRUE(injected);
  FixedLagSmoother s(Params(FusionMode::kRI), d.vehicle);
  SmootherStatus before, after;
  RunOptions opt;
  opt.hook = [&](const StreamItem& it) {
    if (it.kind == StreamItem::kImu) {
      const double t = TimeOf(it.imu.stamp_ns);
      if (before.stamp_ns == 0 && t >= 11.95) before = s.status();
      if (after.stamp_ns == 0 && t >= 12.4) after = s.status();
    }
    return true;
  };
  RunStream(s, d.stream, opt);
  ASSERT_GT(outlier_ns, 0);
  std::printf("before: radar ratio %.3f max %.3f fused %u rejected %u | after: ratio %.3f max %.3f fused %u rejected %u\n",
              before.radar.test_ratio, before.radar.test_ratio_max, before.radar.fused, before.radar.rejected,
              after.radar.test_ratio, after.radar.test_ratio_max, after.radar.fused, after.radar.rejected);
  // THEN before it the radar is consistent: median ratio of a 1-d Gaussian |r|/3 ≈ 0.674/3
  EXPECT_GT(before.radar.fused, 40u);  // ~63 beams/s
  EXPECT_LT(before.radar.test_ratio, 0.5);
  EXPECT_GT(before.radar.test_ratio, 0.05);
  EXPECT_LE(before.radar.rejected, 2u);  // 0.27 % of 63/s are expected outside a 3 σ gate
  // and after it the outlier's ratio is far above 1 and it is counted rejected; the median is not moved
  EXPECT_GT(after.radar.test_ratio_max, 10.0);
  EXPECT_GE(after.radar.rejected, 1u);
  EXPECT_LT(after.radar.test_ratio, 0.5);
  EXPECT_TRUE(after.flags & estimation::kFlagRadarFused);
  EXPECT_GE(after.radar.since_fused_s, 0.0);
  EXPECT_LT(after.radar.since_fused_s, 0.1);
  // IMU: every sample of the last second accepted (400 Hz)
  EXPECT_GE(after.imu.fused, 399u);
  EXPECT_EQ(after.imu.rejected, 0u);
  EXPECT_GT(after.solves, 8u);  // a solve per 0.1 s grid node
  EXPECT_GT(after.solve_time_max_s, 0.0);
  EXPECT_GE(after.iterations_max, 1u);
  EXPECT_EQ(after.degradation, DegradationLevel::kNominal);
}

TEST(SmootherStatus, LidarGapClearsTheLidarFusedFlagWithinHalfASecond) {
  Drive d(16.0, 32);
  FixedLagSmoother s(Params(FusionMode::kLRI), d.vehicle);
  RunOptions opt;
  const double gap_from_s = 12.0;
  // GIVEN LiDAR scans stop arriving at 12 s (the smoother is not told: a silent sensor)
  opt.hook = [&](const StreamItem& it) {
    return !(it.kind == StreamItem::kLidar && TimeOf(it.arrival_ns) >= gap_from_s);
  };
  const RunResult r = RunStream(s, d.stream, opt);
  double last_with_flag_s = -1.0, first_without_flag_s = -1.0;
  int with_flag_before = 0, before = 0;
  for (const EstimatorState& st : r.states) {
    const double t = TimeOf(st.stamp_ns);
    const bool lidar = st.flags & estimation::kFlagLidarFused;
    if (t > 8.0 && t < gap_from_s) {
      ++before;
      with_flag_before += lidar;
    }
    if (t >= gap_from_s) {
      if (lidar) last_with_flag_s = t;
      else if (first_without_flag_s < 0) first_without_flag_s = t;
      EXPECT_TRUE(st.flags & estimation::kFlagRadarFused) << t;
    }
  }
  std::printf("LiDAR fused flag: %d of %d states before the gap; last set %.4f s, first clear %.4f s\n",
              with_flag_before, before, last_with_flag_s, first_without_flag_s);
  // THEN the flag was on throughout the drive before, and is off for good within 0.5 s of the gap
  EXPECT_EQ(with_flag_before, before);
  ASSERT_GT(first_without_flag_s, 0.0);
  EXPECT_LE(first_without_flag_s, gap_from_s + 0.5);
  EXPECT_LT(last_with_flag_s, first_without_flag_s);
  const SmootherStatus st = s.status();
  EXPECT_EQ(st.lidar.fused, 0u);
  EXPECT_GT(st.lidar.since_fused_s, 3.5);  // 16 s − the last scan (< 12 s)
  EXPECT_FALSE(st.flags & estimation::kFlagLidarFused);
}

struct LoadRun {
  RunResult result;
  std::vector<int> level;       ///< per IMU-rate state
  double max_window_span_s = 0.0;
  bool window_ordered = true;
  estimation::SmootherCounters counters;
};

/// The caller reports an overload (backlog 1000, 1 s behind) for sample times in [from, to).
LoadRun RunWithLoad(const Drive& d, const SmootherParams& p, double from_s, double to_s) {
  FixedLagSmoother s(p, d.vehicle);
  LoadRun out;
  RunOptions opt;
  opt.hook = [&](const StreamItem& it) {
    if (it.kind != StreamItem::kImu) return true;
    const double t = TimeOf(it.imu.stamp_ns);
    if (t >= from_s && t < to_s) s.SetLoad(1000, 1.0);
    else s.SetLoad(0, 0.0);
    if (s.initialised()) {
      const auto w = s.window_stamps();
      for (size_t k = 1; k < w.size(); ++k) out.window_ordered &= w[k] > w[k - 1];
      if (!w.empty()) out.max_window_span_s = std::max(out.max_window_span_s, NsToSeconds(w.back() - w.front()));
      out.level.push_back(static_cast<int>(s.status().degradation));
    }
    return true;
  };
  out.result = RunStream(s, d.stream, opt);
  out.counters = s.counters();
  return out;
}

TEST(SmootherDegradation, LevelsGoUpUnderLoadAndBackDownWhenCaughtUp) {
  Drive d(26.0, 33);
  SmootherParams p = Params(FusionMode::kLRI);
  p.degradation.enabled = true;  // solve_budget_s = 0: driven by SetLoad only (deterministic)
  const double from_s = 10.0, to_s = 14.0;
  const LoadRun nominal = RunWithLoad(d, Params(FusionMode::kLRI), from_s, to_s);
  const LoadRun loaded = RunWithLoad(d, p, from_s, to_s);

  // Level and flags at sample times.
  int max_level = 0;
  double t_level3 = -1, t_back_to_0 = -1;
  bool flags_ok = true;
  for (const EstimatorState& st : loaded.result.states) {
    const double t = TimeOf(st.stamp_ns);
    const bool degraded = st.flags & estimation::kFlagEstimatorDegraded;
    const bool behind = st.flags & estimation::kFlagBehind;
    if (t >= from_s + 0.01 && t < to_s) flags_ok &= behind;
    if (t >= to_s + 0.01) flags_ok &= !behind;
    if (t < from_s) flags_ok &= !degraded;
    if (degraded && t_level3 < 0 && t > from_s + 0.85) t_level3 = t;
    if (t > to_s && !degraded && t_back_to_0 < 0) t_back_to_0 = t;
  }
  for (int l : loaded.level) max_level = std::max(max_level, l);
  std::printf("max level %d, back to nominal at %.3f s, skipped solves %llu, decimated beams %llu, max window %.3f s\n",
              max_level, t_back_to_0, static_cast<unsigned long long>(loaded.counters.solves_skipped),
              static_cast<unsigned long long>(loaded.counters.radar_decimated), loaded.max_window_span_s);
  // THEN the levels climb to 3 (one per raise_after_s = 0.3 s) and come down one per
  // lower_after_s = 2 s after the load ends (3 levels: nominal ~6 s later)
  EXPECT_TRUE(flags_ok);
  EXPECT_EQ(max_level, 3);
  EXPECT_GT(t_level3, 0.0);
  EXPECT_GT(t_back_to_0, to_s + 5.9);
  EXPECT_LT(t_back_to_0, to_s + 6.1);
  EXPECT_EQ(loaded.level.back(), 0);
  EXPECT_GT(loaded.counters.solves_skipped, 20u);
  EXPECT_GT(loaded.counters.radar_decimated, 50u);
  EXPECT_LT(loaded.counters.solves, nominal.counters.solves);
  EXPECT_EQ(nominal.counters.solves_skipped, 0u);
  EXPECT_EQ(nominal.counters.radar_decimated, 0u);
  // and the window stays a window: ordered, and no longer than the lag plus the skipped nodes
  EXPECT_TRUE(loaded.window_ordered);
  EXPECT_LE(loaded.max_window_span_s, p.lag_s + p.degradation.solve_every_nodes * p.node_period_s + 1e-6);
  // and the estimate is finite and close to the nominal run's
  const Alignment a_n = AlignAt(nominal.result.states.front(), TruthAt(d.data, nominal.result.states.front().stamp_ns));
  const Alignment a_l = AlignAt(loaded.result.states.front(), TruthAt(d.data, loaded.result.states.front().stamp_ns));
  const ErrorStats e_n = Score(nominal.result.states, d.data, a_n, from_s, 26.0);
  const ErrorStats e_l = Score(loaded.result.states, d.data, a_l, from_s, 26.0);
  std::printf("v_body_rmse 10-26 s: nominal %.4f degraded %.4f (max %.4f / %.4f)\n", e_n.v_body_rmse,
              e_l.v_body_rmse, e_n.v_body_max, e_l.v_body_max);
  for (const EstimatorState& st : loaded.result.states) {
    ASSERT_TRUE(st.v_world_mps.allFinite() && st.T_world_imu.p.allFinite());
  }
  EXPECT_LT(e_l.v_body_rmse, 2.0 * e_n.v_body_rmse + 0.01);
  EXPECT_LT(e_l.v_body_max, 0.15);
}

TEST(SmootherDegradation, OffByDefaultLoadOnlyRaisesTheBehindFlag) {
  Drive d(14.0, 34);
  const LoadRun plain = RunWithLoad(d, Params(FusionMode::kLRI), 1e9, 1e9);
  const LoadRun loaded = RunWithLoad(d, Params(FusionMode::kLRI), 10.0, 12.0);
  for (int l : loaded.level) ASSERT_EQ(l, 0);
  ASSERT_EQ(plain.result.states.size(), loaded.result.states.size());
  int behind = 0;
  for (size_t k = 0; k < plain.result.states.size(); ++k) {
    const EstimatorState& a = plain.result.states[k];
    const EstimatorState& b = loaded.result.states[k];
    // The same estimate, bit for bit: only the flag differs.
    ASSERT_EQ(a.T_world_imu.p, b.T_world_imu.p);
    ASSERT_EQ(a.v_world_mps, b.v_world_mps);
    ASSERT_EQ(a.flags & ~estimation::kFlagBehind, b.flags & ~estimation::kFlagBehind);
    behind += (b.flags & estimation::kFlagBehind) != 0;
  }
  EXPECT_GT(behind, 700);  // ~2 s at 400 Hz
  EXPECT_LT(behind, 900);
}

TEST(SmootherDegradation, ParamsAreRangeChecked) {
  SmootherParams p;
  EXPECT_TRUE(p.Validate().ok);
  p.degradation.solve_every_nodes = 1;
  EXPECT_NE(p.Validate().reason.find("degradation.solve_every_nodes"), std::string::npos);
  p = SmootherParams{};
  p.degradation.reduced_iterations = p.max_iterations + 1;
  EXPECT_NE(p.Validate().reason.find("degradation.reduced_iterations"), std::string::npos);
  p = SmootherParams{};
  p.degradation.max_behind_s = -1.0;
  EXPECT_NE(p.Validate().reason.find("degradation.max_behind_s"), std::string::npos);
}

}  // namespace
}  // namespace roamer::smoother_test
