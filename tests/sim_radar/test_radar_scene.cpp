// RadarScene: generation near the route, determinism, file round trip and rejection of bad files.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "radar_test_util.h"
#include "roamer/sim/radar_scene.h"

namespace roamer::sim {
namespace {

std::vector<Vec3> LoopRoute(const TerrainModel& t) {
  std::vector<Vec3> r;
  for (int i = 0; i < 600; ++i) {
    const double a = 2.0 * M_PI * i / 600.0;
    const double x = 100.0 * std::cos(a), y = 60.0 * std::sin(a);
    r.emplace_back(x, y, t.Height(x, y));
  }
  return r;
}

double DistanceToRoute(const std::vector<Vec3>& route, double x, double y) {
  double best = 1e18;
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    const Eigen::Vector2d a = route[i].head<2>(), b = route[i + 1].head<2>(), p(x, y);
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - a - t * (b - a)).norm());
  }
  return best;
}

std::string TempPath(const std::string& name) {
  return std::string(ROAMER_BINARY_DIR) + "/test_radar_scene_" + name + ".bin";
}

TEST(RadarScene, GivenRouteThenObjectsLieInTheCorridorAtTheConfiguredDensity) {
  const test::BumpyTerrain terrain;
  const RadarSimParams p;
  const auto route = LoopRoute(terrain);
  const RadarScene s = RadarScene::Generate(terrain, route, p, 42);
  ASSERT_GT(s.reflectors().size(), 100u);
  int counts[4] = {0, 0, 0, 0};
  for (const StaticReflector& r : s.reflectors()) {
    const double d = DistanceToRoute(route, r.p_world_m.x(), r.p_world_m.y());
    ASSERT_LE(d, p.object_corridor_m + 1e-6);
    ASSERT_GE(d, p.trail_clear_half_width_m - 1e-6);
    ASSERT_LE(r.kind, 3);
    ASSERT_GT(r.rcs_m2, 0.0);
    const ObjectKindParams& k = r.kind == 0 ? p.rock : r.kind == 1 ? p.bush : r.kind == 2 ? p.tree : p.post;
    EXPECT_NEAR(r.p_world_m.z(), terrain.Height(r.p_world_m.x(), r.p_world_m.y()) + k.height_m, 1e-9);
    ++counts[r.kind];
  }
  // Corridor area of an ellipse-shaped loop, by Monte Carlo on a grid (independent of the code).
  double area = 0.0;
  for (double x = -190; x < 190; x += 2.0)
    for (double y = -150; y < 150; y += 2.0) {
      const double d = DistanceToRoute(route, x, y);
      area += (d >= p.trail_clear_half_width_m && d <= p.object_corridor_m) * 4.0;
    }
  const double expect_bush = p.bush.density_per_m2 * area;
  EXPECT_NEAR(counts[1], expect_bush, 5.0 * std::sqrt(expect_bush) + 0.02 * expect_bush);
  const double expect_rock = p.rock.density_per_m2 * area;
  EXPECT_NEAR(counts[0], expect_rock, 5.0 * std::sqrt(expect_rock) + 0.02 * expect_rock);
  // Posts every ~45 m along the ~510 m loop.
  EXPECT_NEAR(counts[3], 510.0 / p.post_spacing_m, 2.0);
  EXPECT_FALSE(s.movers().empty());
  for (const MovingReflector& m : s.movers()) EXPECT_GT(m.t_end_s, m.t_start_s);
}

TEST(RadarScene, GivenSameSeedThenSameSceneAndOtherSeedOtherScene) {
  const test::BumpyTerrain terrain;
  const auto route = LoopRoute(terrain);
  const RadarSimParams p;
  const RadarScene a = RadarScene::Generate(terrain, route, p, 7);
  const RadarScene b = RadarScene::Generate(terrain, route, p, 7);
  const RadarScene c = RadarScene::Generate(terrain, route, p, 8);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(RadarScene, GivenWrittenFileThenReadGivesTheSameScene) {
  const test::BumpyTerrain terrain;
  const RadarScene a = RadarScene::Generate(terrain, LoopRoute(terrain), RadarSimParams(), 9);
  const std::string path = TempPath("roundtrip");
  ASSERT_TRUE(a.Write(path));
  const Result<RadarScene> b = RadarScene::Read(path);
  ASSERT_TRUE(b) << b.reason;
  EXPECT_TRUE(a == *b);
  EXPECT_EQ(b->seed(), 9u);
  EXPECT_EQ(b->reflectors().size(), a.reflectors().size());
  EXPECT_DOUBLE_EQ(b->x_min_m(), a.x_min_m());
  std::remove(path.c_str());
}

TEST(RadarScene, GivenTruncatedCorruptOrForeignFileThenReadRejectsItClearly) {
  const test::BumpyTerrain terrain;
  const std::string bytes = RadarScene::Generate(terrain, LoopRoute(terrain), RadarSimParams(), 9).Serialize();
  auto expect_error = [](const std::string& data, const std::string& what) {
    const Result<RadarScene> r = RadarScene::Deserialize(data, "scene.bin");
    EXPECT_FALSE(r) << what;
    EXPECT_NE(r.reason.find(what), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("scene.bin"), std::string::npos) << r.reason;
  };
  expect_error(bytes.substr(0, bytes.size() - 1), "truncated");
  expect_error(bytes.substr(0, 20), "truncated");
  expect_error("", "truncated");
  expect_error(bytes + "x", "trailing");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  expect_error(flipped, "checksum");
  std::string magic = bytes;
  magic[0] = 'X';
  expect_error(magic, "magic");
  std::string version = bytes;
  version[8] = 9;
  expect_error(version, "version");
  EXPECT_FALSE(RadarScene::Read("/nonexistent/dir/scene.bin"));
  // A file cut short on disk.
  const std::string path = TempPath("truncated");
  {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 3));
  }
  const Result<RadarScene> r = RadarScene::Read(path);
  EXPECT_FALSE(r);
  EXPECT_NE(r.reason.find(path), std::string::npos);
  std::remove(path.c_str());
}

TEST(RadarSimParams, GivenDefaultsThenValidAndGivenBadValuesThenReasonNamesThem) {
  EXPECT_TRUE(RadarSimParams().Validate());
  auto reason = [](auto mutate) {
    RadarSimParams p;
    mutate(p);
    const Status s = p.Validate();
    return s.ok ? std::string("ok") : s.reason;
  };
  EXPECT_NE(reason([](RadarSimParams& p) { p.noise_floor_power = 0; }).find("noise.floor_power"), std::string::npos);
  EXPECT_NE(reason([](RadarSimParams& p) { p.bush.density_per_m2 = -1; }).find("bush.density"), std::string::npos);
  EXPECT_NE(reason([](RadarSimParams& p) { p.tree.swerling = 2; }).find("tree.swerling"), std::string::npos);
  EXPECT_NE(reason([](RadarSimParams& p) { p.interference_probability = 1.5; }).find("interference"), std::string::npos);
  EXPECT_NE(reason([](RadarSimParams& p) { p.doppler_window_sll_db = -5; }).find("window"), std::string::npos);
  EXPECT_NE(reason([](RadarSimParams& p) { p.ground_range_step_m = 2.0; }).find("ground_range_step_m"), std::string::npos);
}

}  // namespace
}  // namespace roamer::sim
