// roamer_import's run on small bags made in the test: counts, and every kind of bad input gives a
// clear error (or a counted drop) — missing topic, wrong type, wrong field names, truncated bag,
// NaN points, a bad mapping file; the imu.candump decodes back to the samples.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "importer.h"
#include "roamer/bag/bag_file.h"
#include "roamer/bag/ros_types.h"
#include "roamer/can/candump.h"
#include "roamer/can/xsens.h"
#include "roamer/dataset/dataset.h"
#include "roamer/dataset/radar_points.h"

namespace roamer::import {
namespace {

const std::string kDir = std::string(ROAMER_BINARY_DIR) + "/test_import_work";

std::string Write(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kDir);
  const std::string p = kDir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

const char* kMap = R"(imu:
  topic: /imu
  gyro_unit: deg/s
  accel_unit: g
  axes: frd
radar:
  topic: /radar
  kind: pointcloud
  fields: {x: x, y: y, z: z, doppler: velocity, snr: snr}
  doppler_sign: -1
  T_imu_radar: {translation_m: [1, 0, 0.5], rotation_rpy_deg: [0, 0, 0]}
)";

// 100 IMU samples at 100 Hz, 5 clouds of 10 points, one point in each cloud NaN.
std::string MakeBag(bag::BagFormat f) {
  const std::string path = kDir + (f == bag::BagFormat::kRos1Bag ? "/in.bag" : "/in.mcap");
  std::filesystem::create_directories(kDir);
  bag::BagWriter::Options o;
  o.format = f;
  auto w = bag::BagWriter::Open(path, o);
  EXPECT_TRUE(w) << w.reason;
  auto imu = (*w)->AddTopic("/imu", "sensor_msgs/Imu");
  auto pc = (*w)->AddTopic("/radar", "sensor_msgs/PointCloud2");
  bag::PointFieldNames names;
  names.snr = "snr";
  for (int i = 0; i < 100; ++i) {
    bag::ImuReading r;
    r.stamp_ns = 1'600'000'000'000'000'000LL + i * 10'000'000LL;
    r.angular_velocity = Vec3(90.0, 0.0, 45.0);   // deg/s, FRD
    r.linear_acceleration = Vec3(0.0, 0.0, -1.0);  // g, FRD: gravity reaction points up = −z
    EXPECT_TRUE((*w)->Write(*imu, r.stamp_ns, bag::MakeImu((*w)->dialect(), r, i)));
    if (i % 20 == 0) {
      std::vector<bag::CloudPoint> pts;
      for (int k = 0; k < 10; ++k) pts.push_back({10.0 + k, 1.0, 0.0, 2.0, 15.0});
      pts[3].y = std::nan("");
      EXPECT_TRUE((*w)->Write(*pc, r.stamp_ns, bag::MakePointCloud((*w)->dialect(), r.stamp_ns, "radar", i, pts, names)));
    }
  }
  EXPECT_TRUE((*w)->Close());
  return path;
}

Result<ImportReport> Import(const std::string& bag, const std::string& map_text, const std::string& out = "out") {
  ImportOptions o;
  o.bag_file = bag;
  o.map_file = Write("map.yaml", map_text);
  o.out_dir = kDir + "/" + out;
  o.default_vehicle = std::string(ROAMER_CONFIG_DIR) + "/vehicle.yaml";
  return RunImport(o);
}

TEST(Import, UnitsAxesSignsAndCountsInBothFormats) {
  for (bag::BagFormat f : {bag::BagFormat::kRos1Bag, bag::BagFormat::kMcapRos2}) {
    auto r = Import(MakeBag(f), kMap);
    ASSERT_TRUE(r) << r.reason;
    EXPECT_EQ(r->imu, 100u);
    EXPECT_EQ(r->radar_scans, 5u);
    EXPECT_EQ(r->radar_points, 45u);
    EXPECT_EQ(r->radar_points_dropped, 5u);  // the NaN points, counted
    auto ds = dataset::OpenDataset(kDir + "/out");
    ASSERT_TRUE(ds) << ds.reason;
    EXPECT_TRUE(ds->imported());
    EXPECT_FALSE(ds->HasFile("lidar_odometry.tum"));
    auto scans = dataset::ReadRadarPointsFile(ds->paths().radar_points);
    ASSERT_TRUE(scans) << scans.reason;
    ASSERT_EQ(scans->size(), 5u);
    EXPECT_EQ(scans->front().points.front().radial_speed_mps, -2.0);  // doppler_sign -1
    std::ifstream in(ds->paths().imu_samples);
    std::string line;
    std::getline(in, line);
    // deg/s → rad/s and FRD → FLU: (90, 0, 45)°/s → (π/2, −0, −π/4); −1 g on z → +9.80665.
    EXPECT_NE(line.find(" 9.8066499999999994 "), std::string::npos) << line;
    EXPECT_NE(line.find("1.5707963267948966"), std::string::npos) << line;
    EXPECT_NE(line.find("-0.78539816339744828"), std::string::npos) << line;

    // imu.candump: the same samples through the Xsens encoder, decoded back to within half an
    // LSB, SampleTime in 100 µs ticks from the first sample, stamps the sample stamps.
    ASSERT_TRUE(ds->HasFile("imu.candump"));
    std::ifstream cd(ds->paths().imu_candump);
    const can::XsensCanConfig cfg;  // vehicle.yaml's LSBs are the encoder defaults
    std::vector<can::XsensSample> got;
    std::vector<int64_t> stamps;
    int frames = 0;
    while (std::getline(cd, line)) {
      can::TimedFrame tf;
      ASSERT_TRUE(can::ParseCandumpLine(line, &tf)) << line;
      const can::XsensMessage m = can::ClassifyXsensFrame(tf.frame, cfg);
      ASSERT_NE(m, can::XsensMessage::kUnknown) << line;
      if (m == can::XsensMessage::kSampleTime) {
        got.emplace_back();
        stamps.push_back(tf.stamp_ns);
      }
      ASSERT_FALSE(got.empty()) << "a sample must start with SampleTime: " << line;
      ASSERT_TRUE(can::DecodeXsensFrame(tf.frame, m, cfg, &got.back())) << line;
      ++frames;
    }
    EXPECT_EQ(frames, 500);
    ASSERT_EQ(got.size(), 100u);
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].sample_time_ticks, 100u * i);  // 10 ms = 100 ticks
      EXPECT_EQ(got[i].group_counter, i);
      EXPECT_EQ(stamps[i], 1'600'000'000'000'000'000LL + static_cast<int64_t>(i) * 10'000'000LL);
      EXPECT_LE((got[i].gyro_radps - Vec3(M_PI / 2, 0.0, -M_PI / 4)).cwiseAbs().maxCoeff(), 0.5 * cfg.gyro_lsb_radps);
      EXPECT_LE((got[i].accel_mps2 - Vec3(0.0, 0.0, 9.80665)).cwiseAbs().maxCoeff(), 0.5 * cfg.accel_lsb_mps2);
    }
  }
}

TEST(Import, MissingTopicListsWhatTheBagHas) {
  std::string map = kMap;
  map.replace(map.find("/imu"), 4, "/imu0");
  auto r = Import(MakeBag(bag::BagFormat::kMcapRos2), map);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("imu topic '/imu0' is not in the bag"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("/radar (sensor_msgs/PointCloud2)"), std::string::npos) << r.reason;
}

TEST(Import, WrongTypeAndWrongFieldNames) {
  std::string map = kMap;
  map.replace(map.find("topic: /radar"), 13, "topic: /imu  ");
  auto r = Import(MakeBag(bag::BagFormat::kRos1Bag), map);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("has type sensor_msgs/Imu, expected sensor_msgs/PointCloud2"), std::string::npos) << r.reason;
  map = kMap;
  map.replace(map.find("doppler: velocity"), 17, "doppler: v_doppler_mps");
  r = Import(MakeBag(bag::BagFormat::kRos1Bag), map);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("topic /radar message 0"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("'v_doppler_mps' not in the cloud"), std::string::npos) << r.reason;
}

TEST(Import, TruncatedBagIsAnError) {
  for (bag::BagFormat f : {bag::BagFormat::kRos1Bag, bag::BagFormat::kMcapRos2}) {
    const std::string path = MakeBag(f);
    std::ifstream in(path, std::ios::binary);
    std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    std::ofstream(path, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size() / 2));
    auto r = Import(path, kMap, "trunc");
    ASSERT_FALSE(r);
    EXPECT_FALSE(dataset::OpenDataset(kDir + "/trunc")) << "no valid dataset may be left behind";
  }
}

TEST(Import, BadMappingFileNamesTheKey) {
  std::string map = kMap;
  map.replace(map.find("kind: pointcloud"), 16, "kind: beams     ");
  auto r = Import(MakeBag(bag::BagFormat::kRos1Bag), map);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("kind"), std::string::npos) << r.reason;
  r = Import(MakeBag(bag::BagFormat::kRos1Bag), std::string(kMap) + "extra_key: 1\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("extra_key"), std::string::npos) << r.reason;
}

TEST(ImportMap, EveryExampleUnderConfigImportLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(ROAMER_CONFIG_DIR) + "/import")) {
    if (e.path().extension() != ".yaml") continue;
    const ImportMap m = LoadImportMap(e.path().string());
    EXPECT_FALSE(m.imu.topic.empty()) << e.path();
    if (!m.radar.topic.empty()) {
      EXPECT_FALSE(m.radar.fields.doppler.empty()) << e.path();
    }
    ++n;
  }
  EXPECT_GE(n, 3);
  const ImportMap sim = LoadImportMap(std::string(ROAMER_CONFIG_DIR) + "/import/roamer_sim.yaml");
  EXPECT_EQ(sim.radar.fields.snr, "intensity");
  EXPECT_NEAR(sim.radar.T_imu_radar.p.x(), 1.20, 1e-12);
  EXPECT_EQ(sim.ground_truth.twist_topic, "/ground_truth/twist");
}

}  // namespace
}  // namespace roamer::import
