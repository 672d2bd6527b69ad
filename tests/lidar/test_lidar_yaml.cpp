// config/lidar_bridge.yaml loader: the committed file loads with the expected values, and bad
// files give an error naming the key.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "roamer/config/lidar_yaml.h"
#include "roamer/config/vehicle_yaml.h"

namespace roamer::config {
namespace {

const std::string kConfigDir = ROAMER_CONFIG_DIR;

VehicleParams Vehicle() { return LoadVehicleFile(kConfigDir + "/vehicle.yaml"); }

const char* kFixture = R"(
bridge:
  wait_for_subscribers_s: 2.0
  stop_at_end: false
source:
  type: udp
  file:
    path: poses.tum
    mode: rate
    rate_factor: 4.0
    start_offset_s: 2.5
    output_latency_s: 0.03
  udp:
    bind_address: 10.0.0.7
    port: 50000
chain:
  max_gap_s: 0.7
  max_speed_mps: 30.0
  min_quality: 0.25
covariance:
  mode: scaled_by_dt
  rot_sigma_rad: 0.004
  trans_sigma_m: 0.03
withhold:
  enabled: true
  start_s: 50.0
  end_s: 80.0
)";

TEST(LidarYaml, CommittedFileLoads) {
  const LidarBridgeParams p = LoadLidarBridgeFile(kConfigDir + "/lidar_bridge.yaml");
  EXPECT_EQ(p.source.type, lidar::LidarSourceType::kTumFile);
  EXPECT_EQ(p.source.udp.bind_address, "127.0.0.1");
  EXPECT_EQ(p.chain.covariance_mode, lidar::CovarianceMode::kConstant);
  EXPECT_FALSE(p.chain.withhold_enabled);
  const VehicleParams v = Vehicle();
  EXPECT_LT((p.chain.T_imu_lidar.R - v.T_imu_lidar.R).norm(), 1e-15);
  EXPECT_LT((p.chain.T_imu_lidar.p - v.T_imu_lidar.p).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(p.chain.nominal_period_s, 1.0 / v.lidar_rate_hz);
  EXPECT_EQ(p.source.file.path.rfind(kConfigDir + "/", 0), 0u) << p.source.file.path;
}

TEST(LidarYaml, FixtureRoundTrip) {
  const ParamReader r = ParamReader::FromString(kFixture, "fixture.yaml");
  const LidarBridgeParams p = LoadLidarBridge(r, Vehicle(), "/base");
  r.Finish();
  EXPECT_EQ(p.source.type, lidar::LidarSourceType::kUdp);
  EXPECT_DOUBLE_EQ(p.wait_for_subscribers_s, 2.0);
  EXPECT_FALSE(p.stop_at_end);
  EXPECT_EQ(p.source.file.path, "/base/poses.tum");
  EXPECT_EQ(p.source.file.mode, lidar::ReplayMode::kRate);
  EXPECT_DOUBLE_EQ(p.source.file.rate_factor, 4.0);
  EXPECT_DOUBLE_EQ(p.source.file.start_offset_s, 2.5);
  EXPECT_DOUBLE_EQ(p.source.file.output_latency_s, 0.03);
  EXPECT_EQ(p.source.udp.bind_address, "10.0.0.7");
  EXPECT_EQ(p.source.udp.port, 50000);
  EXPECT_DOUBLE_EQ(p.chain.max_gap_s, 0.7);
  EXPECT_DOUBLE_EQ(p.chain.max_speed_mps, 30.0);
  EXPECT_FLOAT_EQ(p.chain.min_quality, 0.25f);
  EXPECT_DOUBLE_EQ(p.chain.out_of_order_tol_s, lidar::LidarChainParams{}.out_of_order_tol_s);
  EXPECT_EQ(p.chain.covariance_mode, lidar::CovarianceMode::kScaledByDt);
  EXPECT_DOUBLE_EQ(p.chain.rot_sigma_rad, 0.004);
  EXPECT_DOUBLE_EQ(p.chain.trans_sigma_m, 0.03);
  EXPECT_TRUE(p.chain.withhold_enabled);
  EXPECT_DOUBLE_EQ(p.chain.withhold_start_s, 50.0);
  EXPECT_DOUBLE_EQ(p.chain.withhold_end_s, 80.0);
  // Effective values are logged for every key, defaults included.
  bool saw_default = false;
  for (const auto& [k, v] : r.Effective())
    if (k == "chain.out_of_order_tol_s" && v.find("default") != std::string::npos)
      saw_default = true;
  EXPECT_TRUE(saw_default);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    const ParamReader r = ParamReader::FromString(yaml, "bad.yaml");
    LoadLidarBridge(r, Vehicle(), "/base");
    r.Finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

TEST(LidarYaml, BadFilesNameTheKey) {
  EXPECT_EQ(ErrorOf(kFixture), "");
  std::string e = ErrorOf(Replace(kFixture, "type: udp", "type: serial"));
  EXPECT_NE(e.find("source.type"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "mode: rate", "mode: sometimes"));
  EXPECT_NE(e.find("source.file.mode"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "mode: scaled_by_dt", "mode: guessed"));
  EXPECT_NE(e.find("covariance.mode"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "trans_sigma_m: 0.03", "trans_sigma_m: -0.03"));
  EXPECT_NE(e.find("covariance.trans_sigma_m"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "max_gap_s: 0.7", "max_gap_s: abc"));
  EXPECT_NE(e.find("chain.max_gap_s"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "max_gap_s: 0.7", "max_gap_s: 0"));
  EXPECT_NE(e.find("chain.max_gap_s"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "end_s: 80.0", "end_s: 40.0"));
  EXPECT_NE(e.find("withhold.end_s"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "bind_address: 10.0.0.7", "bind_address: 10.0.0"));
  EXPECT_NE(e.find("source.udp.bind_address"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "  max_gap_s: 0.7", "  max_gap_sec: 0.7"));
  EXPECT_NE(e.find("max_gap_sec"), std::string::npos) << e;  // unknown key
  e = ErrorOf(Replace(kFixture, "  rot_sigma_rad: 0.004\n", ""));
  EXPECT_NE(e.find("covariance.rot_sigma_rad"), std::string::npos) << e;  // missing key
}

TEST(LidarYaml, MissingVehicleFileIsAClearError) {
  const std::string path = ::testing::TempDir() + "/lidar_bridge_novehicle.yaml";
  std::ofstream(path) << kFixture;
  try {
    LoadLidarBridgeFile(path, "/nonexistent/nope.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace roamer::config
