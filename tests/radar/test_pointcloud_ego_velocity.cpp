// Point-cloud ego-velocity front-end: exact without noise, robust to movers and ghosts rendered by
// the simulator's point-cloud radar model, degenerate geometry flagged, bad points counted.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "roamer/radar/pointcloud_ego_velocity.h"
#include "roamer/sim/pointcloud_radar.h"

namespace roamer::radar {
namespace {

RadarPointCloud StaticScan(const Vec3& v_radar, int n, double el_half_deg, uint64_t seed, double noise_mps) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> az(-1.0, 1.0), rr(3.0, 60.0);
  std::normal_distribution<double> nz(0.0, 1.0);
  RadarPointCloud c;
  c.stamp_ns = 123;
  for (int i = 0; i < n; ++i) {
    const double a = az(g) * 60.0 * M_PI / 180.0, e = az(g) * el_half_deg * M_PI / 180.0;
    const Vec3 u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    RadarDetection d;
    d.p_radar_m = rr(g) * u;
    d.radial_speed_mps = -u.dot(v_radar) + noise_mps * nz(g);
    d.snr_db = 20;
    c.points.push_back(d);
  }
  return c;
}

TEST(PointCloudEgoVelocity, ExactRecoveryWithoutNoise) {
  const Vec3 v(8.0, -0.3, 0.2);
  PointCloudEgoVelocityParams p;
  const EgoVelocityEstimate e = PointCloudEgoVelocity(p).Process(StaticScan(v, 40, 15.0, 7, 0.0));
  ASSERT_TRUE(e.valid) << ToString(e.status);
  EXPECT_EQ(e.inliers, 40);
  EXPECT_LT((e.v_radar_mps - v).norm(), 1e-9);
  // Noise-free: the covariance is the floor σ² (HᵀH)⁻¹, positive definite.
  EXPECT_GT(e.covariance.determinant(), 0.0);
  EXPECT_EQ(static_cast<int>(e.radial.size()), p.max_radial_per_scan);
  for (const RadarVelocityMeasurement& r : e.radial) {
    const Vec3 u(std::cos(r.elevation_rad) * std::cos(r.azimuth_rad), std::cos(r.elevation_rad) * std::sin(r.azimuth_rad),
                 std::sin(r.elevation_rad));
    EXPECT_NEAR(r.radial_speed_mps, -u.dot(v), 1e-9);
    EXPECT_TRUE(r.valid);
    EXPECT_EQ(r.stamp_ns, 123);
  }
}

TEST(PointCloudEgoVelocity, OutliersRejectedAndCovarianceHonest) {
  // 60 static points with 0.03 m/s noise + 20 outliers with speeds off by ≥ 1 m/s, 200 scans:
  // measured outlier acceptance and the normalised error of the covariance.
  const Vec3 v(6.0, 0.5, -0.1);
  PointCloudEgoVelocityParams p;
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> off(1.0, 6.0);
  int outliers_accepted = 0, statics_rejected = 0, scans_valid = 0;
  double nees = 0.0;
  for (int s = 0; s < 200; ++s) {
    RadarPointCloud c = StaticScan(v, 80, 15.0, 100 + s, 0.03);
    for (int i = 60; i < 80; ++i) c.points[i].radial_speed_mps += (i % 2 ? 1 : -1) * off(g);
    c.seq = s;
    const EgoVelocityEstimate e = PointCloudEgoVelocity(p).Process(c);
    if (!e.valid) continue;
    ++scans_valid;
    int stat = 0;
    for (int i : e.inlier_indices) (i >= 60 ? outliers_accepted : stat) += 1;
    statics_rejected += 60 - stat;
    const Vec3 err = e.v_radar_mps - v;
    nees += err.dot(e.covariance.inverse() * err);
  }
  EXPECT_EQ(scans_valid, 200);
  EXPECT_EQ(outliers_accepted, 0);
  // |noise| > 0.15 m/s = 5σ is never drawn in 12000 samples at this seed.
  EXPECT_LE(statics_rejected, 12);
  // Mean NEES of a 3-D Gaussian error is 3; allow [2, 4.5] for 200 scans.
  EXPECT_GT(nees / scans_valid, 2.0);
  EXPECT_LT(nees / scans_valid, 4.5);
}

// Flat ground for the simulator's point-cloud model.
class Flat : public sim::TerrainModel {
 public:
  double Height(double, double) const override { return 0.0; }
};

TEST(PointCloudEgoVelocity, MoversAndGhostsOfTheSimulatedRadarAreRejected) {
  // A straight drive at 10 m/s past 300 static reflectors with two movers crossing ahead.
  std::vector<sim::StaticReflector> refl;
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> x(0.0, 400.0), y(-40.0, 40.0), z(0.0, 2.0);
  for (int i = 0; i < 300; ++i) {
    sim::StaticReflector r;
    r.p_world_m = Vec3(x(g), y(g), z(g));
    r.rcs_m2 = 2.0;
    refl.push_back(r);
  }
  std::vector<sim::MovingReflector> movers;
  for (int k = 0; k < 6; ++k) {
    sim::MovingReflector m;
    m.p0_world_m = Vec3(30.0 + 30.0 * k, -15.0 + 5.0 * k, 0.8);
    m.v_world_mps = Vec3(-4.0 + k, 3.0, 0.0);
    m.t_start_s = 0.0;
    m.t_end_s = 30.0;
    m.rcs_m2 = 10.0;
    movers.push_back(m);
  }
  const sim::RadarScene scene = sim::RadarScene::FromObjects(refl, movers, -50, -50, 450, 50, 1);
  Flat flat;
  Pose3 T_imu_radar;
  T_imu_radar.p = Vec3(1.5, 0.0, 1.2);
  sim::PointCloudRadarParams rp;
  ASSERT_TRUE(rp.Validate());
  const sim::PointCloudRadarModel model(rp, T_imu_radar, flat, scene, 5);
  PointCloudEgoVelocityParams p;
  int movers_seen = 0, movers_accepted = 0, ghosts_seen = 0, ghosts_accepted = 0, valid = 0;
  double worst_err = 0.0, worst_z_sigmas = 0.0;
  for (uint64_t i = 0; i < 100; ++i) {
    sim::TruthState s;
    s.t_s = model.ScanTime(i);
    s.T_world_imu.p = Vec3(10.0 * s.t_s, 0.0, 0.5);
    s.v_world_mps = Vec3(10.0, 0.0, 0.0);
    const sim::RenderedScan r = model.Render(s, i, static_cast<int64_t>(i));
    const EgoVelocityEstimate e = PointCloudEgoVelocity(p).Process(r.cloud);
    if (!e.valid) continue;
    ++valid;
    worst_err = std::max(worst_err, (e.v_radar_mps - r.v_radar_mps).head<2>().norm());
    const Vec3 err = e.v_radar_mps - r.v_radar_mps;
    // Elevation is weakly observed (flat ground, ±15° FOV, 1° elevation noise): score the
    // vertical against its own σ.
    worst_z_sigmas = std::max(worst_z_sigmas, std::abs(err.z()) / std::sqrt(e.covariance(2, 2)));
    std::vector<bool> in(r.cloud.points.size(), false);
    for (int k : e.inlier_indices) in[k] = true;
    for (size_t k = 0; k < r.truth.size(); ++k) {
      if (r.truth[k] == sim::PointTruth::kMover) {
        ++movers_seen;
        movers_accepted += in[k];
      } else if (r.truth[k] == sim::PointTruth::kGhost) {
        ++ghosts_seen;
        ghosts_accepted += in[k];
      }
    }
  }
  EXPECT_EQ(valid, 100);
  EXPECT_LT(worst_err, 0.1);
  EXPECT_LT(worst_z_sigmas, 4.0);
  ASSERT_GT(movers_seen, 50);
  ASSERT_GT(ghosts_seen, 100);
  // A mover or ghost whose range rate happens to lie within 0.15 m/s of the static model is
  // indistinguishable (a mover crossing the line of sight); the rest must go. Measured at these
  // seeds: 10 of 156 mover points and 3 of 296 ghosts accepted.
  EXPECT_LT(static_cast<double>(movers_accepted) / movers_seen, 0.1);
  EXPECT_LT(static_cast<double>(ghosts_accepted) / ghosts_seen, 0.03);
  std::printf("movers accepted %d of %d, ghosts accepted %d of %d, worst horizontal |dv| %.4f m/s, worst vertical %.2f sigma\n",
              movers_accepted, movers_seen, ghosts_accepted, ghosts_seen, worst_err, worst_z_sigmas);
}

TEST(PointCloudEgoVelocity, DegenerateGeometryIsFlagged) {
  const Vec3 v(5.0, 0.2, 0.0);
  PointCloudEgoVelocityParams p;
  // All points in the radar's horizontal plane: v_z unobserved, 2-D solve, not valid in 3-D.
  const EgoVelocityEstimate planar = PointCloudEgoVelocity(p).Process(StaticScan(v, 30, 0.0, 9, 0.0));
  EXPECT_EQ(planar.status, EgoVelocityStatus::kOk);
  EXPECT_TRUE(planar.vertical_unobserved);
  EXPECT_FALSE(planar.valid);
  EXPECT_LT((planar.v_radar_mps.head<2>() - v.head<2>()).norm(), 1e-9);
  EXPECT_FALSE(planar.radial.empty());  // each radial speed still constrains the smoother
  // All points at one bearing: nothing but the speed along it is observed.
  RadarPointCloud line = StaticScan(v, 30, 10.0, 9, 0.0);
  for (auto& d : line.points) {
    d.p_radar_m = Vec3(10, 1, 0.5) * (1.0 + 0.01 * d.snr_db);
    d.radial_speed_mps = -d.p_radar_m.normalized().dot(v);
  }
  const EgoVelocityEstimate one = PointCloudEgoVelocity(p).Process(line);
  EXPECT_FALSE(one.valid);
  EXPECT_NE(one.status, EgoVelocityStatus::kOk);
  // Too few points.
  EXPECT_EQ(PointCloudEgoVelocity(p).Process(StaticScan(v, 5, 10.0, 9, 0.0)).status, EgoVelocityStatus::kTooFewPoints);
}

TEST(PointCloudEgoVelocity, NonFiniteAndGatedPointsAreCountedNotUsed) {
  const Vec3 v(5.0, 0.2, 0.1);
  RadarPointCloud c = StaticScan(v, 30, 10.0, 4, 0.0);
  c.points[0].p_radar_m.x() = std::nan("");
  c.points[1].radial_speed_mps = std::numeric_limits<double>::infinity();
  c.points[2].p_radar_m = Vec3(0.1, 0, 0);   // nearer than min_range_m
  c.points[3].radial_speed_mps = 90.0;       // beyond max_abs_radial_speed_mps
  PointCloudEgoVelocityParams p;
  const EgoVelocityEstimate e = PointCloudEgoVelocity(p).Process(c);
  EXPECT_EQ(e.dropped_non_finite, 2);
  EXPECT_EQ(e.dropped_gate, 2);
  ASSERT_TRUE(e.valid);
  EXPECT_LT((e.v_radar_mps - v).norm(), 1e-9);
  PointCloudEgoVelocityParams bad;
  bad.min_range_m = 5;
  bad.max_range_m = 1;
  EXPECT_FALSE(bad.Validate());
}

}  // namespace
}  // namespace roamer::radar
