// The ROS 2 keys of config/lidar_bridge.yaml and config/imu_can_reader.yaml: the shipped files
// load with the ROS 2 sources selected, and a bad value is an error naming its key.
#include <gtest/gtest.h>

#include <string>

#include "roamer/config/imu_can_yaml.h"
#include "roamer/config/lidar_yaml.h"
#include "roamer/config/param_reader.h"
#include "roamer/config/vehicle_yaml.h"
#include "services/ros2_state_mirror/ros2_mirror_params.h"

namespace roamer::config {
namespace {

const std::string kDir = ROAMER_CONFIG_DIR;

LidarBridgeParams Bridge(const std::vector<std::pair<std::string, std::string>>& sets) {
  ParamReader r = ParamReader::FromFile(kDir + "/lidar_bridge.yaml");
  for (const auto& [k, v] : sets) r.Override(k, v);
  return LoadLidarBridge(r, LoadVehicleFile(kDir + "/vehicle.yaml"), kDir);
}

std::string BridgeError(const std::vector<std::pair<std::string, std::string>>& sets) {
  try {
    Bridge(sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Ros2Yaml, BridgeRos2SourceLoadsWithTheVehicleExtrinsicOrIdentity) {
  const VehicleParams v = LoadVehicleFile(kDir + "/vehicle.yaml");
  LidarBridgeParams p = Bridge({{"source.type", "ros2_odometry"}});
  EXPECT_EQ(p.source.type, lidar::LidarSourceType::kRos2Odometry);
  EXPECT_EQ(p.source.ros2.topic, "/Odometry");
  EXPECT_TRUE(p.chain.T_imu_lidar.R.isApprox(v.T_imu_lidar.R));
  EXPECT_TRUE(p.chain.T_imu_lidar.p.isApprox(v.T_imu_lidar.p));
  p = Bridge({{"source.type", "ros2_odometry"}, {"source.ros2.child_frame_to_imu", "identity"}});
  EXPECT_TRUE(p.chain.T_imu_lidar.R.isIdentity());
  EXPECT_EQ(p.chain.T_imu_lidar.p.norm(), 0.0);
  p = Bridge({{"source.type", "ros2_odometry"},
              {"source.ros2.child_frame_to_imu", "custom"},
              {"source.ros2.custom_T_imu_child",
               "{translation_m: [0.1, 0.2, 0.3], rotation_rpy_deg: [0, 0, 90]}"}});
  EXPECT_NEAR(p.chain.T_imu_lidar.p.y(), 0.2, 1e-12);
  EXPECT_NEAR(p.chain.T_imu_lidar.R(1, 0), 1.0, 1e-12);
}

TEST(Ros2Yaml, BridgeBadRos2ValuesNameTheirKey) {
  EXPECT_NE(BridgeError({{"source.type", "ros2_odometry"}, {"source.ros2.topic", "Odometry"}})
                .find("source.ros2.topic"),
            std::string::npos);
  EXPECT_NE(BridgeError({{"source.type", "ros2_odometry"}, {"source.ros2.child_frame_to_imu", "lidar"}})
                .find("source.ros2.child_frame_to_imu"),
            std::string::npos);
  EXPECT_NE(BridgeError({{"source.type", "ros2"}}).find("source.type"), std::string::npos);
}

TEST(Ros2Yaml, ImuReaderRos2SourceLoadsAndBadStampModeNamesItsKey) {
  ParamReader r = ParamReader::FromFile(kDir + "/imu_can_reader.yaml");
  r.Override("source", "ros2_imu");
  r.Override("ros2.stamp", "mapped");
  const ImuCanReaderParams p = LoadImuCanReader(r);
  EXPECT_EQ(p.ros2_topic, "/imu/data");
  EXPECT_EQ(p.ros2.stamp, can::Ros2ImuStamp::kMapped);
  EXPECT_DOUBLE_EQ(p.ros2.rate_hz, p.xsens.output_rate_hz);
  ParamReader bad = ParamReader::FromFile(kDir + "/imu_can_reader.yaml");
  bad.Override("source", "ros2_imu");
  bad.Override("ros2.stamp", "sensor");
  try {
    LoadImuCanReader(bad);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ros2.stamp"), std::string::npos) << e.what();
  }
}

TEST(Ros2Yaml, MirrorFileLoadsAndBadValuesNameTheirKey) {
  const ParamReader r = ParamReader::FromFile(kDir + "/ros2_state_mirror.yaml");
  const Ros2MirrorParams p = LoadRos2Mirror(r);
  EXPECT_EQ(p.odometry_dds_topic, "rt/roamer/odometry");
  EXPECT_EQ(p.tf_dds_topic, "rt/tf");
  EXPECT_DOUBLE_EQ(p.odometry_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(p.tf_rate_hz, 10.0);
  EXPECT_EQ(p.world_frame_id, "roamer_world");
  EXPECT_EQ(p.body_frame_id, "roamer_imu");
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"odometry_topic", "roamer/odometry"},
           {"odometry_rate_hz", "0"},
           {"tf_rate_hz", "-1"},
           {"body_frame_id", "roamer_world"},
           {"tf_topic", "/tf/"}}) {
    ParamReader bad = ParamReader::FromFile(kDir + "/ros2_state_mirror.yaml");
    bad.Override("mirror." + key, value);
    try {
      LoadRos2Mirror(bad);
      ADD_FAILURE() << key << "=" << value << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("mirror." + key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace roamer::config
