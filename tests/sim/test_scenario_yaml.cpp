// Scenario loader: checked-in scenarios load, every key round-trips, bad files name the key.
#include <gtest/gtest.h>

#include "roamer/config/scenario_yaml.h"
#include "sim_test_util.h"

namespace roamer::sim {
namespace {

using config::ConfigError;
using config::LoadScenarioString;

TEST(ScenarioYaml, CheckedInScenariosLoadAndValidate) {
  for (const char* name : {"default", "twisty", "lidar_degraded"}) {
    const ScenarioParams p = test::LoadScenario(name);
    EXPECT_EQ(p.name, name);
    EXPECT_TRUE(p.Validate().ok) << p.Validate().reason;
    EXPECT_GE(p.route.size(), 10u);
  }
  const ScenarioParams d = test::LoadScenario("default");
  EXPECT_EQ(d.route.front().name, "start");
  EXPECT_EQ(d.route.back().name, "finish");
  EXPECT_EQ(d.t0_ns, 1'700'000'000LL * 1'000'000'000LL);
  ASSERT_EQ(d.terrain.steps.size(), 1u);
  EXPECT_DOUBLE_EQ(d.terrain.steps[0].drop_m, 7.0);
  EXPECT_DOUBLE_EQ(d.radar_scene.at("tree_density_per_m2"), 0.0015);
  const ScenarioParams l = test::LoadScenario("lidar_degraded");
  ASSERT_EQ(l.lidar.degradations.size(), 1u);
  EXPECT_EQ(l.lidar.degradations[0].kind, LidarDegradation::Kind::kUnderReport);
  EXPECT_DOUBLE_EQ(l.lidar.degradations[0].t_end_s - l.lidar.degradations[0].t_start_s, 20.0);
}

constexpr const char* kFull = R"(
name: rt
description: "round trip"
t0_s: 1700000123
initial_rest_s: 2.5
final_rest_s: 0.5
route:
  a: [0, 0, 0, 0]
  b: [50, 10, 6, 4.5]
  c: [100, 0, 9, 0]
terrain:
  hill_amplitude_m: 0.7
  hill_wavelength_min_m: 50
  hill_wavelength_max_m: 200
  hill_components: 3
  roughness: 1.7
  bump_amplitude_1m_m: 0.02
  bump_spectrum_exponent: 1.1
  bump_wavelength_min_m: 0.6
  bump_wavelength_max_m: 4.0
  bump_components: 12
  patch_wavelength_m: 60
  patch_depth: 0.3
  steps:
    s1: {x_m: 1, y_m: 2, dir_x: 0, dir_y: 1, drop_m: 3, width_m: 9}
dynamics:
  wheelbase_m: 2.5
  track_m: 1.5
  imu_height_m: 0.7
  heave_hz: 1.4
  pitch_hz: 2.0
  roll_hz: 1.8
  damping_ratio: 0.4
  roll_per_lat_accel: 0.01
  pitch_per_long_accel: 0.005
  sideslip_per_lat_accel: 0.02
  max_lat_accel_mps2: 5
  max_accel_mps2: 2
  max_decel_mps2: 3
  path_smoothing_m: 2
  speed_smoothing_s: 1.0
imu:
  clock_offset_s: 10.5
  clock_drift_ppm: -20
  sensor_latency_s: 0.002
  bus_bitrate_bps: 500000
  rx_jitter_mean_s: 0.0002
  rx_spike_probability: 0.01
  rx_spike_mean_s: 0.003
  turn_on_bias_scale: 2
  engine_idle_hz: 25
  engine_hz_per_mps: 3
  engine_accel_idle_mps2: 0.05
  engine_accel_per_mps: 0.04
  engine_gyro_per_accel: 0.02
  shock_rate_per_m: 0.3
  shock_accel_mps2: 4
  shock_gyro_per_accel: 0.04
  shock_freq_min_hz: 20
  shock_freq_max_hz: 50
  shock_decay_s: 0.05
  status_word: 7
lidar:
  first_sample_s: 0.02
  jitter_rot_rad: 0.001
  jitter_trans_m: 0.02
  step_trans_noise_frac: 0.004
  rot_walk_rad_per_sqrt_m: 0.00003
  scale_error_sigma: 0.005
  scale_walk_per_sqrt_m: 0.0002
  yaw_drift_sigma_rad_per_m: 0.00002
  yaw_drift_walk_rad_per_m_sqrt_m: 0.000001
  z_drift_sigma: 0.003
  tilt_walk_rad_per_sqrt_s: 0.0003
  tilt_bound_rad: 0.004
  outlier_rate_per_s: 0.02
  outlier_trans_m: 0.6
  outlier_rot_rad: 0.02
  latency_mean_s: 0.05
  latency_jitter_s: 0.01
  degradations:
    u: {kind: under_report, t_start_s: 1, t_end_s: 2, scale: 0.5}
    f: {kind: freeze, t_start_s: 3, t_end_s: 4}
    s: {kind: slide, t_start_s: 5, t_end_s: 6, slide_velocity_mps: [0.5, 0, 0]}
    d: {kind: dropout, t_start_s: 7, t_end_s: 8}
radar_scene:
  rock_density_per_m2: 0.01
  movers_per_minute: 2
)";

TEST(ScenarioYaml, EveryKeyRoundTrips) {
  const ScenarioParams p = LoadScenarioString(kFull, "full.yaml");
  EXPECT_EQ(p.name, "rt");
  EXPECT_EQ(p.description, "round trip");
  EXPECT_EQ(p.t0_ns, 1700000123LL * 1000000000LL);
  EXPECT_DOUBLE_EQ(p.initial_rest_s, 2.5);
  EXPECT_DOUBLE_EQ(p.final_rest_s, 0.5);
  ASSERT_EQ(p.route.size(), 3u);
  EXPECT_EQ(p.route[1].name, "b");
  EXPECT_DOUBLE_EQ(p.route[1].x_m, 50);
  EXPECT_DOUBLE_EQ(p.route[1].y_m, 10);
  EXPECT_DOUBLE_EQ(p.route[1].speed_mps, 6);
  EXPECT_DOUBLE_EQ(p.route[1].stop_s, 4.5);
  EXPECT_DOUBLE_EQ(p.terrain.hill_amplitude_m, 0.7);
  EXPECT_DOUBLE_EQ(p.terrain.hill_wavelength_min_m, 50);
  EXPECT_DOUBLE_EQ(p.terrain.hill_wavelength_max_m, 200);
  EXPECT_EQ(p.terrain.hill_components, 3);
  EXPECT_DOUBLE_EQ(p.terrain.roughness, 1.7);
  EXPECT_DOUBLE_EQ(p.terrain.bump_amplitude_1m_m, 0.02);
  EXPECT_DOUBLE_EQ(p.terrain.bump_spectrum_exponent, 1.1);
  EXPECT_DOUBLE_EQ(p.terrain.bump_wavelength_min_m, 0.6);
  EXPECT_DOUBLE_EQ(p.terrain.bump_wavelength_max_m, 4.0);
  EXPECT_EQ(p.terrain.bump_components, 12);
  EXPECT_DOUBLE_EQ(p.terrain.patch_wavelength_m, 60);
  EXPECT_DOUBLE_EQ(p.terrain.patch_depth, 0.3);
  ASSERT_EQ(p.terrain.steps.size(), 1u);
  EXPECT_DOUBLE_EQ(p.terrain.steps[0].x_m, 1);
  EXPECT_DOUBLE_EQ(p.terrain.steps[0].y_m, 2);
  EXPECT_DOUBLE_EQ(p.terrain.steps[0].dir_x, 0);
  EXPECT_DOUBLE_EQ(p.terrain.steps[0].dir_y, 1);
  EXPECT_DOUBLE_EQ(p.terrain.steps[0].drop_m, 3);
  EXPECT_DOUBLE_EQ(p.terrain.steps[0].width_m, 9);
  const DynamicsParams& d = p.dynamics;
  EXPECT_DOUBLE_EQ(d.wheelbase_m, 2.5);
  EXPECT_DOUBLE_EQ(d.track_m, 1.5);
  EXPECT_DOUBLE_EQ(d.imu_height_m, 0.7);
  EXPECT_DOUBLE_EQ(d.heave_hz, 1.4);
  EXPECT_DOUBLE_EQ(d.pitch_hz, 2.0);
  EXPECT_DOUBLE_EQ(d.roll_hz, 1.8);
  EXPECT_DOUBLE_EQ(d.damping_ratio, 0.4);
  EXPECT_DOUBLE_EQ(d.roll_per_lat_accel, 0.01);
  EXPECT_DOUBLE_EQ(d.pitch_per_long_accel, 0.005);
  EXPECT_DOUBLE_EQ(d.sideslip_per_lat_accel, 0.02);
  EXPECT_DOUBLE_EQ(d.max_lat_accel_mps2, 5);
  EXPECT_DOUBLE_EQ(d.max_accel_mps2, 2);
  EXPECT_DOUBLE_EQ(d.max_decel_mps2, 3);
  EXPECT_DOUBLE_EQ(d.path_smoothing_m, 2);
  EXPECT_DOUBLE_EQ(d.speed_smoothing_s, 1.0);
  const ImuSimParams& i = p.imu;
  EXPECT_DOUBLE_EQ(i.clock_offset_s, 10.5);
  EXPECT_DOUBLE_EQ(i.clock_drift_ppm, -20);
  EXPECT_DOUBLE_EQ(i.sensor_latency_s, 0.002);
  EXPECT_DOUBLE_EQ(i.bus_bitrate_bps, 500000);
  EXPECT_DOUBLE_EQ(i.rx_jitter_mean_s, 0.0002);
  EXPECT_DOUBLE_EQ(i.rx_spike_probability, 0.01);
  EXPECT_DOUBLE_EQ(i.rx_spike_mean_s, 0.003);
  EXPECT_DOUBLE_EQ(i.turn_on_bias_scale, 2);
  EXPECT_DOUBLE_EQ(i.engine_idle_hz, 25);
  EXPECT_DOUBLE_EQ(i.engine_hz_per_mps, 3);
  EXPECT_DOUBLE_EQ(i.engine_accel_idle_mps2, 0.05);
  EXPECT_DOUBLE_EQ(i.engine_accel_per_mps, 0.04);
  EXPECT_DOUBLE_EQ(i.engine_gyro_per_accel, 0.02);
  EXPECT_DOUBLE_EQ(i.shock_rate_per_m, 0.3);
  EXPECT_DOUBLE_EQ(i.shock_accel_mps2, 4);
  EXPECT_DOUBLE_EQ(i.shock_gyro_per_accel, 0.04);
  EXPECT_DOUBLE_EQ(i.shock_freq_min_hz, 20);
  EXPECT_DOUBLE_EQ(i.shock_freq_max_hz, 50);
  EXPECT_DOUBLE_EQ(i.shock_decay_s, 0.05);
  EXPECT_EQ(i.status_word, 7u);
  const LidarOdometryParams& l = p.lidar;
  EXPECT_DOUBLE_EQ(l.first_sample_s, 0.02);
  EXPECT_DOUBLE_EQ(l.jitter_rot_rad, 0.001);
  EXPECT_DOUBLE_EQ(l.jitter_trans_m, 0.02);
  EXPECT_DOUBLE_EQ(l.step_trans_noise_frac, 0.004);
  EXPECT_DOUBLE_EQ(l.rot_walk_rad_per_sqrt_m, 0.00003);
  EXPECT_DOUBLE_EQ(l.scale_error_sigma, 0.005);
  EXPECT_DOUBLE_EQ(l.scale_walk_per_sqrt_m, 0.0002);
  EXPECT_DOUBLE_EQ(l.yaw_drift_sigma_rad_per_m, 0.00002);
  EXPECT_DOUBLE_EQ(l.yaw_drift_walk_rad_per_m_sqrt_m, 0.000001);
  EXPECT_DOUBLE_EQ(l.z_drift_sigma, 0.003);
  EXPECT_DOUBLE_EQ(l.tilt_walk_rad_per_sqrt_s, 0.0003);
  EXPECT_DOUBLE_EQ(l.tilt_bound_rad, 0.004);
  EXPECT_DOUBLE_EQ(l.outlier_rate_per_s, 0.02);
  EXPECT_DOUBLE_EQ(l.outlier_trans_m, 0.6);
  EXPECT_DOUBLE_EQ(l.outlier_rot_rad, 0.02);
  EXPECT_DOUBLE_EQ(l.latency_mean_s, 0.05);
  EXPECT_DOUBLE_EQ(l.latency_jitter_s, 0.01);
  ASSERT_EQ(l.degradations.size(), 4u);
  EXPECT_EQ(l.degradations[0].kind, LidarDegradation::Kind::kUnderReport);
  EXPECT_DOUBLE_EQ(l.degradations[0].scale, 0.5);
  EXPECT_EQ(l.degradations[1].kind, LidarDegradation::Kind::kFreeze);
  EXPECT_EQ(l.degradations[2].kind, LidarDegradation::Kind::kSlide);
  EXPECT_DOUBLE_EQ(l.degradations[2].slide_velocity_mps.x(), 0.5);
  EXPECT_EQ(l.degradations[3].kind, LidarDegradation::Kind::kDropout);
  EXPECT_DOUBLE_EQ(l.degradations[3].t_start_s, 7);
  EXPECT_DOUBLE_EQ(l.degradations[3].t_end_s, 8);
  EXPECT_DOUBLE_EQ(p.radar_scene.at("rock_density_per_m2"), 0.01);
  EXPECT_DOUBLE_EQ(p.radar_scene.at("movers_per_minute"), 2);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadScenarioString(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kMinimal = "name: m\nroute:\n  a: [0, 0, 0, 0]\n  b: [100, 0, 8, 0]\n";

TEST(ScenarioYaml, MinimalFileUsesDefaults) {
  const ScenarioParams p = LoadScenarioString(kMinimal, "min.yaml");
  EXPECT_DOUBLE_EQ(p.dynamics.wheelbase_m, DynamicsParams{}.wheelbase_m);
  EXPECT_TRUE(p.lidar.degradations.empty());
}

TEST(ScenarioYaml, BadFilesNameTheKey) {
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "terrain:\n  rougness: 1\n").find("terrain.rougness"), std::string::npos);
  EXPECT_NE(ErrorOf("name: m\nroute:\n  a: [0, 0, 0]\n  b: [100, 0, 8, 0]\n").find("route.a"), std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "lidar:\n  degradations:\n    x: {kind: blur, t_start_s: 1, t_end_s: 2}\n")
                .find("lidar.degradations.x.kind"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "lidar:\n  latency_mean_s: 0.01\n  latency_jitter_s: 0.02\n")
                .find("lidar.latency_jitter_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "imu:\n  clock_drift_ppm: abc\n").find("imu.clock_drift_ppm"),
            std::string::npos);
  EXPECT_NE(ErrorOf("route:\n  a: [0, 0, 0, 0]\n  b: [100, 0, 8, 0]\n").find("name"), std::string::npos);
  EXPECT_NE(ErrorOf("name: m\nroute:\n  a: [0, 0, 0, 0]\n").find("route"), std::string::npos);
  EXPECT_NE(ErrorOf("name: [unclosed\n").find("bad.yaml"), std::string::npos);
  EXPECT_NE(ErrorOf("name: m\nroute:\n  a: [0, 0, 0, 0]\n  b: [0.5, 0, 8, 0]\n").find("route.b"), std::string::npos);
}

}  // namespace
}  // namespace roamer::sim
