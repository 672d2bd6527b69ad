// The drive: scenario statistics, physical smoothness, exact self-consistency of the truth.
#include <gtest/gtest.h>

#include <cmath>

#include "roamer/sim/drive.h"
#include "sim_test_util.h"

namespace roamer::sim {
namespace {

// Intervals of at least min_s with |v| < 0.05 m/s, strictly inside the drive.
int CountStops(const Drive& d, double min_s) {
  int stops = 0;
  double rest_start = -1.0;
  bool left_start = false;
  for (double t = 0.0; t <= d.duration_s(); t += 0.01) {
    const bool rest = d.truth().At(t).v_world_mps.norm() < 0.05;
    if (!rest) left_start = true;
    if (rest && rest_start < 0.0) rest_start = t;
    if (!rest && rest_start >= 0.0) {
      if (left_start && t - rest_start >= min_s && rest_start > 0.0) ++stops;
      rest_start = -1.0;
    }
  }
  return stops;
}

TEST(Drive, DefaultScenarioMatchesThePaperDrive) {
  const Drive d = test::BuildDrive("default");
  const DriveStats s = d.Stats();
  EXPECT_GE(s.distance_m, 900.0);
  EXPECT_LE(s.distance_m, 1000.0);
  EXPECT_GE(s.top_speed_mps, 11.0);
  EXPECT_LE(s.top_speed_mps, 13.0);
  EXPECT_GE(s.duration_s, 100.0);
  EXPECT_LE(s.duration_s, 125.0);
  // 1.5 s at rest at the start and at the end of ~110 s, nothing else.
  EXPECT_GT(s.rest_share, 0.02);
  EXPECT_LT(s.rest_share, 0.05);
  // The LiDAR dropout window of the paper (50–80 s) is mid-drive, at speed.
  for (double t = 50.0; t <= 80.0; t += 1.0) EXPECT_GT(d.SpeedAt(t), 2.0) << t;
  // Back near the start.
  EXPECT_LT(s.end_to_start_m, 15.0);
  // Rough terrain: elevation change, pitch/roll excitation, ride height that varies.
  EXPECT_GT(s.max_height_m - s.min_height_m, 5.0);
  EXPECT_GT(s.max_abs_pitch_rad, 3.0 * M_PI / 180.0);
  EXPECT_GT(s.max_abs_roll_rad, 2.0 * M_PI / 180.0);
  EXPECT_GT(s.ride_height_max_m - s.ride_height_min_m, 0.05);
  EXPECT_GT(s.rms_vert_accel_mps2, 0.3);
}

TEST(Drive, StartsAndEndsExactlyAtRest) {
  const Drive d = test::BuildDrive("default");
  const ScenarioParams sc = test::LoadScenario("default");
  const TruthState s0 = d.truth().At(0.0);
  for (double t = 0.0; t < sc.initial_rest_s; t += 0.05) {
    const TruthState s = d.truth().At(t);
    EXPECT_LT(s.v_world_mps.norm(), 1e-9) << t;
    EXPECT_LT(s.omega_imu_radps.norm(), 1e-9) << t;
    EXPECT_LT((s.T_world_imu.p - s0.T_world_imu.p).norm(), 1e-9) << t;
    // At rest the IMU measures gravity only: f = R^T (0, 0, g).
    const Vec3 f = s.T_world_imu.R.transpose() * Vec3(0, 0, d.gravity_mps2());
    EXPECT_LT((s.specific_force_imu_mps2 - f).norm(), 1e-9);
  }
  // After the stop the body still rocks on its suspension (ζ = 0.35): settled within 1 mm/s.
  EXPECT_LT(d.truth().At(d.duration_s() - 0.5 * sc.final_rest_s).v_world_mps.norm(), 1e-3);
  EXPECT_LT(d.SpeedAt(d.duration_s() - 0.5 * sc.final_rest_s), 1e-12);
}

TEST(Drive, TwistyHasStandstillsAndIsSlow) {
  const Drive d = test::BuildDrive("twisty");
  const DriveStats s = d.Stats();
  EXPECT_EQ(CountStops(d, 2.5), 3);
  EXPECT_LT(s.top_speed_mps, 7.0);
  EXPECT_GT(s.distance_m, 250.0);
  EXPECT_LE(s.duration_s, 125.0);
  EXPECT_GT(s.rest_share, 0.1);
}

TEST(Drive, TruthDerivativesAreConsistent) {
  // v = dp/dt, a = dv/dt and R(t)ᵀR(t+h) = Exp(ω h) to the precision of central differences.
  const Drive d = test::BuildDrive("default");
  const double h = 1e-4;
  double max_v = 0, max_a = 0, max_w = 0, max_accel = 0, max_rate = 0;
  for (double t = 0.5; t < d.duration_s() - 0.5; t += 0.173) {
    const TruthState s = d.truth().At(t), sp = d.truth().At(t + h), sm = d.truth().At(t - h);
    const Vec3 v_num = (sp.T_world_imu.p - sm.T_world_imu.p) / (2 * h);
    const Vec3 a_num = (sp.v_world_mps - sm.v_world_mps) / (2 * h);
    const Vec3 w_num = LogSO3(sm.T_world_imu.R.transpose() * sp.T_world_imu.R) / (2 * h);
    max_v = std::max(max_v, (v_num - s.v_world_mps).norm());
    max_a = std::max(max_a, (a_num - s.a_world_mps2).norm());
    max_w = std::max(max_w, (w_num - s.omega_imu_radps).norm());
    max_accel = std::max(max_accel, s.a_world_mps2.norm());
    max_rate = std::max(max_rate, s.omega_imu_radps.norm());
    const Vec3 f = s.T_world_imu.R.transpose() * (s.a_world_mps2 - Vec3(0, 0, -d.gravity_mps2()));
    ASSERT_LT((f - s.specific_force_imu_mps2).norm(), 1e-9);
  }
  EXPECT_LT(max_v, 1e-5);
  // The acceleration is piecewise linear between 2.5 ms knots (jerk jumps there), which a
  // central difference across a knot resolves only to ~jerk jump × h.
  EXPECT_LT(max_a, 5e-3);
  EXPECT_LT(max_w, 1e-4);
  // Physical for an off-road buggy on a rough trail (no teleporting through bumps).
  EXPECT_LT(max_accel, 30.0);
  EXPECT_LT(max_rate, 2.5);
  std::printf("max |a_world| %.2f m/s^2, max |omega| %.3f rad/s\n", max_accel, max_rate);
}

TEST(Drive, DeterministicFromSeed) {
  const Drive a = test::BuildDrive("default", 7), b = test::BuildDrive("default", 7), c = test::BuildDrive("default", 8);
  double diff_ab = 0.0, diff_ac = 0.0;
  for (double t = 0.0; t < a.duration_s(); t += 0.731) {
    const TruthState sa = a.truth().At(t), sb = b.truth().At(t), sc = c.truth().At(t);
    diff_ab = std::max(diff_ab, (sa.T_world_imu.p - sb.T_world_imu.p).norm() +
                                    (sa.specific_force_imu_mps2 - sb.specific_force_imu_mps2).norm());
    diff_ac = std::max(diff_ac, (sa.T_world_imu.p - sc.T_world_imu.p).norm());
  }
  EXPECT_EQ(diff_ab, 0.0);
  EXPECT_GT(diff_ac, 0.1);  // another seed, another terrain
  EXPECT_EQ(a.terrain().Height(12.3, -45.6), b.terrain().Height(12.3, -45.6));
}

TEST(Drive, CopiesShareTheSameDrive) {
  const Drive a = test::BuildDrive("twisty");
  Drive b = a;
  const Drive c = std::move(b);
  EXPECT_EQ(&a.truth(), &c.truth());
  EXPECT_EQ(a.truth().At(10.0).T_world_imu.p, c.truth().At(10.0).T_world_imu.p);
}

TEST(Drive, RoutePolylineFollowsTheGround) {
  const Drive d = test::BuildDrive("default");
  const std::vector<Vec3> poly = d.route_polyline();
  ASSERT_GT(poly.size(), 800u);
  double max_gap = 0.0;
  for (size_t i = 1; i < poly.size(); ++i) max_gap = std::max(max_gap, (poly[i] - poly[i - 1]).head<2>().norm());
  EXPECT_LT(max_gap, 1.05);
  for (const Vec3& p : poly) EXPECT_DOUBLE_EQ(p.z(), d.terrain().Height(p.x(), p.y()));
  // Start of the polyline is under the IMU at t = 0.
  EXPECT_LT((poly.front().head<2>() - d.truth().At(0.0).T_world_imu.p.head<2>()).norm(), 1e-6);
}

TEST(Terrain, AnalyticNormalMatchesFiniteDifferences) {
  const Drive d = test::BuildDrive("default");
  const TerrainModel& t = d.terrain();
  for (double x = -20; x < 300; x += 37.1) {
    for (double y = -120; y < 100; y += 29.3) {
      const Vec3 n = t.Normal(x, y);
      const double e = 1e-4;
      const Vec3 fd = Vec3(-(t.Height(x + e, y) - t.Height(x - e, y)) / (2 * e),
                           -(t.Height(x, y + e) - t.Height(x, y - e)) / (2 * e), 1.0)
                          .normalized();
      EXPECT_LT((n - fd).norm(), 1e-6);
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      // The base class default (5 cm central differences) agrees to what its step resolves.
      EXPECT_LT((t.TerrainModel::Normal(x, y) - n).norm(), 0.02);
    }
  }
}

TEST(Drive, RejectsBadScenarios) {
  ScenarioParams sc = test::LoadScenario("default");
  sc.route.resize(1);
  EXPECT_FALSE(Drive::Build(sc, test::LoadVehicle(), 1));
  sc = test::LoadScenario("default");
  sc.route[3].x_m = std::nan("");
  const auto r = Drive::Build(sc, test::LoadVehicle(), 1);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("route.loop_3"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace roamer::sim
