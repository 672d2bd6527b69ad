// Evaluation metrics on hand-made trajectories with known errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "roamer/core/time.h"
#include "roamer/eval/evaluate.h"
#include "roamer/eval/metrics.h"
#include "roamer/eval/velocity_csv.h"

namespace roamer::eval {
namespace {

TumPose P(double t_s, const Vec3& p, const Mat3& R = Mat3::Identity()) {
  TumPose tp;
  tp.stamp_ns = SecondsToNs(t_s);
  tp.pose = {R, p};
  return tp;
}

Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// A straight drive along x, 1 m per sample at 10 Hz, samples 0..n.
std::vector<TumPose> Straight(int n) {
  std::vector<TumPose> v;
  for (int k = 0; k <= n; ++k) v.push_back(P(0.1 * k, Vec3(k, 0, 0)));
  return v;
}

// A curvy 3D drive with changing attitude (to make RPE/APE non-trivial).
std::vector<TumPose> Curvy(int n) {
  std::vector<TumPose> v;
  for (int k = 0; k <= n; ++k) {
    const double s = 0.05 * k;
    v.push_back(P(0.01 * k, Vec3(20 * std::sin(s), 15 * (1 - std::cos(s)), 0.5 * std::sin(3 * s)),
                  FromRollPitchYaw(0.05 * std::sin(2 * s), 0.03 * std::cos(s), s)));
  }
  return v;
}

AssociatedPoses Assoc(const std::vector<TumPose>& truth, const std::vector<TumPose>& est) {
  return AssociatePoses(truth, est, AssociationParams{});
}

TEST(EvalStats, MatchesNumpyDefinitions) {
  const ErrorStats s = ComputeStats({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // ddof = 0
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(ComputeStats({}).n, 0u);
}

TEST(EvalPairs, ConsecutivePairsByPathAsEvoHandComputed) {
  // Steps: 4, 4, 4 (sum 12 ≥ 10 at index 3), then 2 ×5 (sum 10 ≥ 10 at index 8: equality counts),
  // then 9, 0.5, 0.5 (sum 10 at index 11), then 3, 3 (sum 6: never reached).
  const std::vector<double> steps = {4, 4, 4, 2, 2, 2, 2, 2, 9, 0.5, 0.5, 3, 3};
  std::vector<Vec3> pos{Vec3::Zero()};
  for (double s : steps) pos.push_back(pos.back() + Vec3(s, 0, 0));
  const auto pairs = FilterPairsByPath(pos, 10.0);
  // Recorded indices 3, 8, 11 → pairs (3, 8), (8, 11). Index 0 is never a pair start (as evo).
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], (std::pair<size_t, size_t>{3, 8}));
  EXPECT_EQ(pairs[1], (std::pair<size_t, size_t>{8, 11}));
}

TEST(EvalPairs, PathLengthNotDisplacement) {
  // Back and forth along x: 6 m out, 6 m back. Displacement 0, path 12 m ≥ 10 at index 4.
  std::vector<Vec3> pos;
  for (double x : {0.0, 3.0, 6.0, 3.0, 0.0, 3.0, 6.0, 3.0, 0.0}) pos.push_back(Vec3(x, 0, 0));
  const auto pairs = FilterPairsByPath(pos, 10.0);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], (std::pair<size_t, size_t>{4, 8}));
  EXPECT_TRUE(FilterPairsByPath({}, 10.0).empty());
  EXPECT_TRUE(FilterPairsByPath({Vec3::Zero()}, 10.0).empty());
}

TEST(EvalMetrics, IdenticalTrajectoriesGiveZero) {
  const auto truth = Curvy(800);
  const auto a = Assoc(truth, truth);
  EXPECT_EQ(a.est.size(), truth.size());
  const RpeResult rpe = ComputeRpe(a, 10.0);
  ASSERT_GT(rpe.pairs.size(), 3u);
  EXPECT_LT(rpe.full_stats.max, 1e-12);
  EXPECT_LT(rpe.trans_stats.max, 1e-12);
  EXPECT_LT(ComputeApe(a).trans_stats.max, 1e-12);
}

TEST(EvalMetrics, ConstantOffsetGivesKnownApeAndZeroRpe) {
  const auto truth = Curvy(800);
  auto est = truth;
  for (auto& p : est) p.pose.p += Vec3(1.0, 2.0, 2.0);  // |offset| = 3 m
  const auto a = Assoc(truth, est);
  const ApeResult ape = ComputeApe(a);
  EXPECT_NEAR(ape.trans_stats.rmse, 3.0, 1e-12);
  EXPECT_NEAR(ape.trans_stats.std, 0.0, 1e-9);
  // A world-frame translation offset does not change any relative motion.
  EXPECT_LT(ComputeRpe(a, 10.0).full_stats.max, 1e-12);
  // Aligned, the offset disappears.
  EXPECT_LT(ComputeApe(a, Alignment::kSe3).trans_stats.rmse, 1e-9);
  EXPECT_LT(ComputeApe(a, Alignment::kYaw).trans_stats.rmse, 1e-9);
}

TEST(EvalMetrics, AlignmentRemovesARigidYawAndShift) {
  const auto truth = Curvy(800);
  const Pose3 T{Rz(0.5), Vec3(3, -4, 0.2)};
  auto est = truth;
  for (auto& p : est) p.pose = T * p.pose;
  const auto a = Assoc(truth, est);
  EXPECT_GT(ComputeApe(a).trans_stats.rmse, 1.0);
  const ApeResult yaw = ComputeApe(a, Alignment::kYaw);
  EXPECT_LT(yaw.trans_stats.rmse, 1e-9);
  EXPECT_LT((yaw.T_truth_est.R - Rz(-0.5)).norm(), 1e-9);
  EXPECT_LT(ComputeApe(a, Alignment::kSe3).trans_stats.rmse, 1e-9);
  // A rigid change of the estimate's world frame leaves RPE untouched.
  EXPECT_LT(ComputeRpe(a, 10.0).full_stats.max, 1e-9);
}

TEST(EvalMetrics, ScaleErrorGivesKnownTranslationRpe) {
  // Truth: 1 m per sample along x. Estimate: 1.01 m per sample (1 % scale error).
  const auto truth = Straight(100);
  auto est = truth;
  for (auto& p : est) p.pose.p *= 1.01;
  const auto a = Assoc(truth, est);
  const RpeResult rpe = ComputeRpe(a, 10.0);
  // Estimate path marks every 10 samples (10.1 m ≥ 10) at 10, 20, …, 100: 9 pairs; each has
  // E = translation 0.1 m: full = trans = 0.1, std 0.
  ASSERT_EQ(rpe.pairs.size(), 9u);
  EXPECT_EQ(rpe.pairs.front(), (std::pair<size_t, size_t>{10, 20}));
  EXPECT_NEAR(rpe.trans_stats.rmse, 0.1, 1e-9);
  EXPECT_NEAR(rpe.full_stats.rmse, 0.1, 1e-9);
  EXPECT_NEAR(rpe.full_stats.std, 0.0, 1e-9);
  // Pairs from the truth path: marks at 10, 20, … too (10 m exactly), the same pairs.
  EXPECT_EQ(ComputeRpe(a, 10.0, PairsFrom::kTruth).pairs.size(), 9u);
}

TEST(EvalMetrics, HeadingDriftGivesKnownFullRpe) {
  // Truth: straight along x, attitude identity. Estimate: same positions, yaw drifting by α per
  // sample, R_k = Rz(α k). For the pair (i, i+10), by hand:
  //   Q_rel = {I, (10,0,0)},  P_rel = {Rz(10α), Rz(−iα)(10,0,0)}
  //   E = Q_rel⁻¹ P_rel = {Rz(10α), Rz(−iα)(10,0,0) − (10,0,0)}
  //   ‖t(E)‖ = 10 · 2 sin(iα/2),   ‖E − I‖_F² = 4 (1 − cos 10α) + ‖t(E)‖²
  const double alpha = 0.002;
  const auto truth = Straight(100);
  auto est = truth;
  for (size_t k = 0; k < est.size(); ++k) est[k].pose.R = Rz(alpha * k);
  const RpeResult rpe = ComputeRpe(Assoc(truth, est), 10.0);
  ASSERT_EQ(rpe.pairs.size(), 9u);
  for (size_t n = 0; n < rpe.pairs.size(); ++n) {
    const double i = static_cast<double>(rpe.pairs[n].first);
    const double t = 20.0 * std::sin(i * alpha / 2.0);
    EXPECT_NEAR(rpe.trans_m[n], t, 1e-9) << n;
    EXPECT_NEAR(rpe.full[n], std::sqrt(4.0 * (1.0 - std::cos(10 * alpha)) + t * t), 1e-9) << n;
    EXPECT_NEAR(rpe.rot_deg[n], 10 * alpha * 180.0 / M_PI, 1e-9) << n;
  }
}

TEST(EvalAssociation, NearestWithinMaxDtAndInterpolation) {
  const auto truth = Straight(10);  // t = 0, 0.1, …, 1.0; x = 0 … 10
  std::vector<TumPose> est = {P(0.103, Vec3(1, 0, 0)), P(0.207, Vec3(2, 0, 0)),
                              P(0.5, Vec3(5, 0, 0)), P(2.0, Vec3(9, 0, 0))};
  const AssociatedPoses a = AssociatePoses(truth, est, AssociationParams{});
  ASSERT_EQ(a.est.size(), 2u);  // 3 ms: yes; 7 ms: no; exact: yes; beyond the end: no
  EXPECT_EQ(a.est_unmatched, 2u);
  EXPECT_EQ(a.truth[0].pose.p.x(), 1.0);
  EXPECT_EQ(a.truth[1].pose.p.x(), 5.0);

  AssociationParams ip;
  ip.method = AssociationMethod::kInterpolate;
  ip.max_gap_s = 0.2;
  std::vector<TumPose> mid = {P(0.05, Vec3::Zero())};
  std::vector<TumPose> rot_truth = {P(0.0, Vec3(0, 0, 0), Rz(0.0)), P(0.1, Vec3(1, 0, 0), Rz(0.4))};
  const AssociatedPoses b = AssociatePoses(rot_truth, mid, ip);
  ASSERT_EQ(b.truth.size(), 1u);
  EXPECT_NEAR(b.truth[0].pose.p.x(), 0.5, 1e-12);
  EXPECT_LT((b.truth[0].pose.R - Rz(0.2)).norm(), 1e-12);
  ip.max_gap_s = 0.05;  // bracket too wide
  EXPECT_EQ(AssociatePoses(rot_truth, mid, ip).est.size(), 0u);
}

TEST(EvalVelocity, BiasAndAlternatingErrors) {
  std::vector<VelocitySample> truth, est;
  for (int k = 0; k < 100; ++k) {
    VelocitySample t;
    t.stamp_ns = SecondsToNs(0.01 * k);
    t.v_body_mps = Vec3(10.0 + 0.01 * k, 0.1, 0.0);
    truth.push_back(t);
    VelocitySample e = t;
    e.v_body_mps += Vec3(k % 2 ? 0.1 : -0.1, 0.2, -0.05);
    est.push_back(e);
  }
  const VelocityErrors v = ComputeVelocityErrors(AssociateVelocities(truth, est, {}));
  EXPECT_NEAR(v.fwd.rmse, 0.1, 1e-12);
  EXPECT_NEAR(v.fwd.mean, 0.0, 1e-12);
  EXPECT_NEAR(v.fwd.std, 0.1, 1e-12);
  EXPECT_NEAR(v.lat.rmse, 0.2, 1e-12);
  EXPECT_NEAR(v.lat.std, 0.0, 1e-9);
  EXPECT_NEAR(v.vert.rmse, 0.05, 1e-12);
}

TEST(EvalEvaluate, WindowJsonAndTable) {
  // Heading error only after t = 5 s: a window before it sees none.
  const auto truth = Straight(100);  // 10 s
  auto est = truth;
  for (size_t k = 50; k < est.size(); ++k) est[k].pose.p.y() = 0.3;
  EvalInputs in;
  in.truth = truth;
  in.est = est;
  EvalOptions o;
  o.t1_s = 4.5;
  auto before = Evaluate(in, o);
  ASSERT_TRUE(before) << before.reason;
  EXPECT_EQ(before->poses_matched, 46u);
  EXPECT_LT(before->ape.trans_stats.max, 1e-12);
  EXPECT_EQ(before->rpe.pairs.size(), 3u);  // marks at 10, 20, 30, 40
  o.t1_s.reset();
  auto all = Evaluate(in, o);
  ASSERT_TRUE(all);
  EXPECT_NEAR(all->ape.trans_stats.max, 0.3, 1e-12);
  const std::string text = ToJson(*all, o);
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(json.is_object()) << text;
  for (const char* key : {"rpe10_full_rmse", "rpe10_full_std", "rpe10_trans_rmse_m",
                          "rpe10_trans_std_m", "ape_trans_rmse_m", "vel_fwd_rmse_mps",
                          "vel_fwd_std_mps", "vel_lat_rmse_mps", "vel_vert_rmse_mps"})
    EXPECT_TRUE(json.contains(key)) << key;
  EXPECT_NEAR(json["ape_trans_rmse_m"].get<double>(), all->ape.trans_stats.rmse, 1e-12) << text;
  EXPECT_EQ(json["alignment"], "none") << text;
  // No velocity given: null, and a warning.
  EXPECT_TRUE(json["vel_fwd_rmse_mps"].is_null()) << text;
  EXPECT_NE(FormatTable(*all, o).find("RPE 10 m full"), std::string::npos);
  // A window with no estimate is an error, as is a reversed window.
  o.t0_s = 20.0;
  o.t1_s = 30.0;
  EXPECT_FALSE(Evaluate(in, o));
  o.t0_s = 5.0;
  o.t1_s = 4.0;
  EXPECT_FALSE(Evaluate(in, o));
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(EvalCsv, ColumnsByNameExtraColumnsAndBadRows) {
  const std::string path = Write("est_vel.csv",
                                 "t_s,extra,v_vert_mps,v_fwd_mps,v_lat_mps\n"
                                 "0.00,9,0.3,10.0,0.1\n"
                                 "0.01,9,0.3,abc,0.1\n"  // not a number
                                 "0.02,9,0.3,10.2\n"     // too few fields
                                 "0.03,9,0.3,nan,0.1\n"  // NaN
                                 "0.04,9,0.3,10.4,0.1\n");
  CsvReadReport rep;
  auto r = ReadEstimateVelocityCsv(path, &rep);
  ASSERT_TRUE(r) << r.reason;
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[1].stamp_ns, SecondsToNs(0.04));
  EXPECT_EQ((*r)[1].v_body_mps, Vec3(10.4, 0.1, 0.3));
  EXPECT_EQ(rep.rows, 5u);
  ASSERT_EQ(rep.errors.size(), 3u);
  EXPECT_EQ(rep.errors[0].first, 3u);
  // The truth format, and a missing column.
  const std::string tpath =
      Write("truth_vel.csv",
            "t_s,vx_world,vy_world,vz_world,vx_body,vy_body,vz_body,wx_body,wy_body,wz_body\n"
            "1.0,1,2,3,4,5,6,7,8,9\n");
  auto t = ReadTruthVelocityCsv(tpath);
  ASSERT_TRUE(t);
  EXPECT_EQ((*t)[0].v_body_mps, Vec3(4, 5, 6));
  auto bad = ReadEstimateVelocityCsv(tpath);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.reason.find("v_fwd_mps"), std::string::npos);
  EXPECT_FALSE(ReadTruthVelocityCsv("/nonexistent.csv"));
}

}  // namespace
}  // namespace roamer::eval
