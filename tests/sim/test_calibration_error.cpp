// Scenario calibration_error: strict parsing, the checked-in miscalibrated scenario, and that the
// LiDAR odometry model and the manifest carry the truth while the vehicle file stays nominal.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "roamer/dataset/dataset.h"
#include "roamer/dataset/writer.h"
#include "roamer/sim/lidar_odometry_model.h"
#include "sim_test_util.h"

namespace roamer::sim {
namespace {

using config::ConfigError;
using config::LoadScenarioString;

constexpr const char* kMinimal = "name: m\nroute:\n  a: [0, 0, 0, 0]\n  b: [100, 0, 8, 0]\n";

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadScenarioString(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationErrorYaml, AbsentBlockIsTheNominalCalibration) {
  const ScenarioParams p = LoadScenarioString(kMinimal, "min.yaml");
  EXPECT_FALSE(p.calibration_error.Any());
  for (const char* name : {"default", "twisty", "lidar_degraded"})
    EXPECT_FALSE(test::LoadScenario(name).calibration_error.Any()) << name;
}

TEST(CalibrationErrorYaml, MiscalibratedScenarioHasTheIssueValues) {
  const ScenarioParams m = test::LoadScenario("miscalibrated");
  const ScenarioParams d = test::LoadScenario("default");
  const CalibrationError& c = m.calibration_error;
  EXPECT_DOUBLE_EQ(c.radar_rpy_deg.z(), 2.0);
  EXPECT_DOUBLE_EQ(c.radar_rpy_deg.x(), 0.0);
  EXPECT_DOUBLE_EQ(c.radar_time_offset_s, 0.025);
  EXPECT_DOUBLE_EQ(c.lidar_time_offset_s, 0.040);
  EXPECT_DOUBLE_EQ(c.radar_time_drift_s_per_s, 0.0);
  // Same drive as the default scenario: route, terrain, sensors.
  ASSERT_EQ(m.route.size(), d.route.size());
  for (size_t i = 0; i < m.route.size(); ++i) EXPECT_DOUBLE_EQ(m.route[i].speed_mps, d.route[i].speed_mps);
  EXPECT_EQ(m.radar_scene, d.radar_scene);
}

TEST(CalibrationErrorYaml, EveryKeyReadsAndDriftApplies) {
  const ScenarioParams p = LoadScenarioString(std::string(kMinimal) +
                                                  "calibration_error:\n  radar_rpy_deg: [0.5, -0.25, 1.5]\n"
                                                  "  radar_time_offset_s: -0.01\n  radar_time_drift_s_per_s: 1e-5\n"
                                                  "  lidar_time_offset_s: 0.03\n  lidar_time_drift_s_per_s: -2e-5\n",
                                              "full.yaml");
  const CalibrationError& c = p.calibration_error;
  EXPECT_TRUE(c.Any());
  EXPECT_DOUBLE_EQ(c.radar_rpy_deg.x(), 0.5);
  EXPECT_DOUBLE_EQ(c.radar_rpy_deg.y(), -0.25);
  EXPECT_DOUBLE_EQ(c.radar_rpy_deg.z(), 1.5);
  EXPECT_NEAR(c.RadarOffsetAt(100.0), -0.01 + 1e-3, 1e-15);
  EXPECT_NEAR(c.LidarOffsetAt(100.0), 0.03 - 2e-3, 1e-15);
  // A stamp t was taken at t − offset(t), held inside the drive.
  EXPECT_NEAR(c.LidarTakenAt(10.0, 50.0), 10.0 - (0.03 - 2e-4), 1e-12);
  EXPECT_DOUBLE_EQ(c.LidarTakenAt(0.01, 50.0), 0.0);
  EXPECT_DOUBLE_EQ(c.RadarTakenAt(49.999, 50.0), 50.0);
}

TEST(CalibrationErrorYaml, TrueRadarRotationIsNominalTimesTheErrorAboutRadarAxes) {
  CalibrationError c;
  c.radar_rpy_deg = Vec3(0.0, 0.0, 2.0);
  Pose3 nominal;
  nominal.R = FromRollPitchYaw(0.1, -0.2, 1.3);
  nominal.p = Vec3(1.0, 0.2, 0.5);
  const Pose3 t = c.TrueImuRadar(nominal);
  EXPECT_EQ(t.p, nominal.p);
  const Vec3 err = LogSO3(nominal.R.transpose() * t.R);
  EXPECT_NEAR(err.z(), 2.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(err.head<2>().norm(), 0.0, 1e-12);
  // Positive yaw turns the boresight (radar +x) to its left (radar +y).
  const Vec3 boresight_in_nominal_radar = nominal.R.transpose() * t.R * Vec3::UnitX();
  EXPECT_GT(boresight_in_nominal_radar.y(), 0.03);
}

TEST(CalibrationErrorYaml, BadValuesNameTheKey) {
  const std::string k = std::string(kMinimal) + "calibration_error:\n";
  EXPECT_NE(ErrorOf(k + "  radar_yaw_deg: 2\n").find("calibration_error.radar_yaw_deg"), std::string::npos);
  EXPECT_NE(ErrorOf(k + "  radar_time_offset_s: 0.7\n").find("calibration_error.radar_time_offset_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(k + "  lidar_time_offset_s: nan\n").find("calibration_error.lidar_time_offset_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(k + "  lidar_time_drift_s_per_s: 0.01\n").find("calibration_error.lidar_time_drift_s_per_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(k + "  radar_time_drift_s_per_s: abc\n").find("calibration_error.radar_time_drift_s_per_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(k + "  radar_rpy_deg: [0, 0, 12]\n").find("calibration_error.radar_rpy_deg"), std::string::npos);
  EXPECT_NE(ErrorOf(k + "  radar_rpy_deg: [0, 0]\n").find("calibration_error.radar_rpy_deg"), std::string::npos);
}

TEST(CalibrationErrorSim, LidarPoseStampedTIsTheTruthAtTMinusOffset) {
  ScenarioParams sc = test::LoadScenario("miscalibrated");
  const VehicleParams veh = test::LoadVehicle();
  auto d = Drive::Build(sc, veh, 1);
  ASSERT_TRUE(d) << d.reason;
  const LidarOdometryModel m(*d, veh.T_imu_lidar, veh.lidar_rate_hz, sc.lidar, 1, false);
  const auto s = m.Generate();
  ASSERT_GT(s.size(), 1000u);
  const Pose3 T_ow = m.T_world_odom().Inverse();
  double max_err_shifted = 0.0, max_err_stamp = 0.0;
  for (const auto& x : s) {
    const double t_taken = std::max(0.0, x.t_s - 0.040);
    const Pose3 at_taken = T_ow * d->truth().At(t_taken).T_world_imu * veh.T_imu_lidar;
    const Pose3 at_stamp = T_ow * d->truth().At(x.t_s).T_world_imu * veh.T_imu_lidar;
    max_err_shifted = std::max(max_err_shifted, LogSE3(at_taken.Inverse() * x.T_odom_lidar).norm());
    max_err_stamp = std::max(max_err_stamp, LogSE3(at_stamp.Inverse() * x.T_odom_lidar).norm());
  }
  EXPECT_LT(max_err_shifted, 1e-9);
  EXPECT_GT(max_err_stamp, 0.3);  // 40 ms at up to 12.5 m/s: ~0.5 m
}

TEST(CalibrationErrorSim, ManifestRecordsTheTruthAndTheVehicleFileStaysNominal) {
  const std::string out = std::filesystem::temp_directory_path() / "roamer_test_calibration_manifest";
  std::filesystem::remove_all(out);
  ScenarioParams sc = LoadScenarioString(std::string(kMinimal) +
                                             "calibration_error:\n  radar_rpy_deg: [0, 0, 2]\n"
                                             "  radar_time_offset_s: 0.025\n  lidar_time_offset_s: 0.04\n",
                                         "short.yaml");
  const std::string sc_file = out + "_scenario.yaml";
  {
    std::ofstream f(sc_file);
    f << kMinimal << "calibration_error:\n  radar_rpy_deg: [0, 0, 2]\n  radar_time_offset_s: 0.025\n"
      << "  lidar_time_offset_s: 0.04\n";
  }
  dataset::DatasetWriteOptions opt;
  opt.out_dir = out;
  opt.scenario_file = sc_file;
  opt.vehicle_file = test::VehiclePath();
  opt.seed = 3;
  const auto rep = dataset::WriteDataset(sc, test::LoadVehicle(), opt);
  ASSERT_TRUE(rep) << rep.reason;
  const auto ds = dataset::OpenDataset(out);
  ASSERT_TRUE(ds) << ds.reason;
  const auto& cal = ds->manifest().calibration_truth;
  ASSERT_EQ(cal.size(), 7u);
  EXPECT_DOUBLE_EQ(cal.at("radar_yaw_deg"), 2.0);
  EXPECT_DOUBLE_EQ(cal.at("radar_time_offset_s"), 0.025);
  EXPECT_DOUBLE_EQ(cal.at("lidar_time_offset_s"), 0.04);
  EXPECT_DOUBLE_EQ(cal.at("radar_roll_deg"), 0.0);
  // The dataset's vehicle file is the nominal one, byte for byte.
  const VehicleParams copied = config::LoadVehicleFile(ds->vehicle_path());
  EXPECT_LT(LogSO3(copied.T_imu_radar.R.transpose() * test::LoadVehicle().T_imu_radar.R).norm(), 1e-15);
  std::filesystem::remove_all(out);
  std::filesystem::remove(sc_file);
}

}  // namespace
}  // namespace roamer::sim
