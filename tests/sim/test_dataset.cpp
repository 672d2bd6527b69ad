// Dataset writer and reader: determinism, verification (truncation, corruption), file contents.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "roamer/can/candump.h"
#include "roamer/can/xsens.h"
#include "roamer/dataset/dataset.h"
#include "roamer/dataset/truth_velocity.h"
#include "roamer/dataset/writer.h"
#include "roamer/formats/tum.h"
#include "sim_test_util.h"

namespace roamer::dataset {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string TempDir(const std::string& name) {
  const fs::path p = fs::path(ROAMER_BINARY_DIR) / "test_tmp" / "sim" / name;
  fs::remove_all(p);
  return p.string();
}

std::string Write(const std::string& scenario, uint64_t seed, const std::string& dir) {
  DatasetWriteOptions o;
  o.out_dir = dir;
  o.scenario_file = sim::test::ScenarioPath(scenario);
  o.vehicle_file = sim::test::VehiclePath();
  o.seed = seed;
  const auto r = WriteDataset(sim::test::LoadScenario(scenario), sim::test::LoadVehicle(), o);
  EXPECT_TRUE(r) << r.reason;
  return dir;
}

// One twisty dataset shared by the tests of this file (writing takes a second or two).
const std::string& Twisty() {
  static const std::string dir = Write("twisty", 1, TempDir("twisty_a"));
  return dir;
}

TEST(Dataset, SameScenarioAndSeedGiveByteIdenticalFiles) {
  const std::string b = Write("twisty", 1, TempDir("twisty_b"));
  const std::string c = Write("twisty", 2, TempDir("twisty_c"));
  const DatasetPaths pa = DatasetPaths::In(Twisty()), pb = DatasetPaths::In(b), pc = DatasetPaths::In(c);
  for (const std::string& name : {std::string("manifest.yaml"), std::string("imu.candump"),
                                  std::string("lidar_odometry.tum"), std::string("truth.tum"),
                                  std::string("truth_velocity.csv"), std::string("radar.yaml"),
                                  std::string("radar_scene.bin"), std::string("scenario.yaml")}) {
    const std::string fa = Slurp(Twisty() + "/" + name), fb = Slurp(b + "/" + name);
    EXPECT_FALSE(fa.empty()) << name;
    EXPECT_TRUE(fa == fb) << name << " differs between two runs with the same seed";
  }
  EXPECT_NE(Slurp(pa.imu_candump), Slurp(pc.imu_candump));
  EXPECT_NE(Slurp(pa.lidar_tum), Slurp(pc.lidar_tum));
  EXPECT_NE(Slurp(pa.truth_tum), Slurp(pc.truth_tum));  // another seed, another terrain
}

TEST(Dataset, OpensAndReportsTheManifest) {
  const auto ds = OpenDataset(Twisty());
  ASSERT_TRUE(ds) << ds.reason;
  EXPECT_EQ(ds->seed(), 1u);
  EXPECT_EQ(ds->scenario_name(), "twisty");
  EXPECT_EQ(ds->t0_ns(), 1700003600LL * 1000000000LL);
  EXPECT_GT(ds->duration_s(), 60.0);
  EXPECT_EQ(ds->manifest().imu_frames, 5 * ds->manifest().imu_samples);
  EXPECT_TRUE(fs::exists(ds->scenario_path()));
  EXPECT_EQ(Slurp(ds->scenario_path()), Slurp(sim::test::ScenarioPath("twisty")));
  EXPECT_EQ(Slurp(ds->vehicle_path()), Slurp(sim::test::VehiclePath()));
  EXPECT_GT(ds->manifest().stats.at("distance_m"), 200.0);
}

TEST(Dataset, RejectsTruncatedCorruptedAndIncompleteDatasets) {
  const std::string dir = TempDir("broken");
  fs::create_directories(dir);
  auto copy = [&]() {
    fs::remove_all(dir);
    fs::copy(Twisty(), dir);
  };
  copy();
  ASSERT_TRUE(OpenDataset(dir)) << OpenDataset(dir).reason;
  // Truncated CAN log.
  {
    const std::string p = dir + "/imu.candump";
    const auto size = fs::file_size(p);
    fs::resize_file(p, size - 17);
    const auto r = OpenDataset(dir);
    ASSERT_FALSE(r);
    EXPECT_NE(r.reason.find("imu.candump"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("truncated"), std::string::npos) << r.reason;
  }
  // One byte changed, same size.
  copy();
  {
    const std::string p = dir + "/truth.tum";
    std::string s = Slurp(p);
    s[s.size() / 2] = s[s.size() / 2] == '1' ? '2' : '1';
    std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
    const auto r = OpenDataset(dir);
    ASSERT_FALSE(r);
    EXPECT_NE(r.reason.find("checksum"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("truth.tum"), std::string::npos) << r.reason;
  }
  // Missing file.
  copy();
  fs::remove(dir + "/lidar_odometry.tum");
  EXPECT_FALSE(OpenDataset(dir));
  // Truncated manifest, missing manifest, manifest that does not list a required file.
  copy();
  {
    const std::string m = Slurp(dir + "/manifest.yaml");
    std::ofstream(dir + "/manifest.yaml", std::ios::binary | std::ios::trunc) << m.substr(0, m.size() / 3);
    const auto r = OpenDataset(dir);
    ASSERT_FALSE(r);
    EXPECT_NE(r.reason.find("manifest.yaml"), std::string::npos) << r.reason;
  }
  copy();
  {
    std::string m = Slurp(dir + "/manifest.yaml");
    const size_t at = m.find("  - {name: radar.yaml");
    ASSERT_NE(at, std::string::npos);
    m.erase(at, m.find('\n', at) - at + 1);
    std::ofstream(dir + "/manifest.yaml", std::ios::binary | std::ios::trunc) << m;
    const auto r = OpenDataset(dir);
    ASSERT_FALSE(r);
    EXPECT_NE(r.reason.find("radar.yaml"), std::string::npos) << r.reason;
  }
  fs::remove(dir + "/manifest.yaml");
  EXPECT_FALSE(OpenDataset(dir));
  EXPECT_FALSE(OpenDataset(dir + "/does_not_exist"));
}

TEST(Dataset, FilesHoldWhatTheManifestSays) {
  const auto ds = OpenDataset(Twisty());
  ASSERT_TRUE(ds);
  const DatasetPaths& p = ds->paths();
  // Truth: TUM poses and velocities at the same IMU instants, one per IMU sample.
  const auto truth = formats::ReadTumFile(p.truth_tum);
  ASSERT_TRUE(truth);
  const auto vel = ReadTruthVelocityFile(p.truth_velocity_csv);
  ASSERT_TRUE(vel) << vel.reason;
  ASSERT_EQ(truth->size(), ds->manifest().imu_samples);
  ASSERT_EQ(vel->size(), truth->size());
  for (size_t k = 0; k < vel->size(); k += 211) {
    // formats::ParseTumLine reads t through a double (~0.2 µs at epoch 1.7e9 s); the CSV is exact.
    EXPECT_NEAR(static_cast<double>((*vel)[k].stamp_ns - (*truth)[k].stamp_ns), 0.0, 1000.0);
    const Vec3 vb = (*truth)[k].pose.R.transpose() * (*vel)[k].v_world_mps;
    EXPECT_LT((vb - (*vel)[k].v_body_mps).norm(), 1e-5);
  }
  EXPECT_GE(vel->front().stamp_ns, ds->t0_ns());
  // CAN log: every line parses, frames come in groups SampleTime, GroupCounter, StatusWord,
  // RateOfTurn, Acceleration, stamps never decrease, and values are quantised to the LSBs.
  std::ifstream in(p.imu_candump);
  std::string line;
  const uint32_t ids[5] = {0x005, 0x006, 0x011, 0x032, 0x034};
  size_t n = 0;
  int64_t last = 0;
  can::XsensCanConfig cfg;
  can::XsensSample xs;
  double max_accel = 0.0;
  while (std::getline(in, line)) {
    can::TimedFrame f;
    ASSERT_TRUE(can::ParseCandumpLine(line, &f).ok) << line;
    ASSERT_EQ(f.frame.id, ids[n % 5]) << line;
    ASSERT_GE(f.stamp_ns, last);
    ASSERT_EQ(f.iface, "can0");
    last = f.stamp_ns;
    const can::XsensMessage kind = can::ClassifyXsensFrame(f.frame, cfg);
    ASSERT_TRUE(can::DecodeXsensFrame(f.frame, kind, cfg, &xs).ok);
    if (n % 5 == 4 && (n / 5) % 97 == 0) {
      // The specific force decoded from CAN is the truth's within vibration + noise.
      const size_t k = n / 5;
      const Vec3 q = xs.accel_mps2 / cfg.accel_lsb_mps2;
      EXPECT_LT((q - q.array().round().matrix()).norm(), 1e-9);
      const int64_t rx_delay = f.stamp_ns - (*vel)[k].stamp_ns;
      EXPECT_GT(rx_delay, 500'000);  // ≥ sensor latency + bus
      EXPECT_LT(rx_delay, 50'000'000);
      max_accel = std::max(max_accel, xs.accel_mps2.norm());
    }
    ++n;
  }
  EXPECT_EQ(n, ds->manifest().imu_frames);
  EXPECT_GT(max_accel, 5.0);  // gravity is in there
  // LiDAR odometry: 10 Hz sample stamps.
  const auto lio = formats::ReadTumFile(p.lidar_tum);
  ASSERT_TRUE(lio);
  ASSERT_EQ(lio->size(), ds->manifest().lidar_samples);
  EXPECT_NEAR(static_cast<double>((*lio)[1].stamp_ns - (*lio)[0].stamp_ns), 1e8, 1000.0);
}

TEST(TruthVelocity, ParsesExactlyAndRejectsBadLines) {
  TruthVelocityRow r;
  r.stamp_ns = 1700000000123456789LL;
  r.v_world_mps = Vec3(1.5, -2.25, 0.125);
  r.v_body_mps = Vec3(3, 0, 0);
  r.omega_body_radps = Vec3(0, 0, 0.5);
  const std::string line = FormatTruthVelocityLine(r);
  EXPECT_EQ(line.substr(0, 21), "1700000000.123456789,");
  TruthVelocityRow back;
  ASSERT_TRUE(ParseTruthVelocityLine(line, &back).ok);
  EXPECT_EQ(back.stamp_ns, r.stamp_ns);
  EXPECT_EQ(back.v_world_mps, r.v_world_mps);
  EXPECT_FALSE(ParseTruthVelocityLine("1.0,2,3", &back).ok);
  EXPECT_FALSE(ParseTruthVelocityLine("1.0,2,3,4,5,6,7,8,9,nan", &back).ok);
  EXPECT_FALSE(ParseTruthVelocityLine("1.0,2,3,4,5,6,7,8,9,x", &back).ok);
  EXPECT_FALSE(ParseTruthVelocityLine("-1.0,2,3,4,5,6,7,8,9,1", &back).ok);
  EXPECT_FALSE(ParseTruthVelocityLine("1.0000000001,2,3,4,5,6,7,8,9,1", &back).ok);
  const std::string path = TempDir("tv") + ".csv";
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << TruthVelocityHeader() << "\n" << line << "\n" << line << "\n";
  const auto rr = ReadTruthVelocityFile(path);
  ASSERT_FALSE(rr);
  EXPECT_NE(rr.reason.find(":3:"), std::string::npos) << rr.reason;  // duplicated stamp
  std::ofstream(path) << "t,x\n";
  EXPECT_FALSE(ReadTruthVelocityFile(path));
}

}  // namespace
}  // namespace roamer::dataset
