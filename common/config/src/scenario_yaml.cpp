#include "roamer/config/scenario_yaml.h"

#include <yaml-cpp/yaml.h>

#include "roamer/config/calibration_error_yaml.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace roamer::config {
namespace {

// Keys of the map at a dotted path of the raw document, in file order (empty if absent).
std::vector<std::string> MapKeys(const YAML::Node& root, const std::string& dotted, const ParamReader& r) {
  YAML::Node n;
  n.reset(root);
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!n.IsMap()) return {};
    const YAML::Node& cn = n;
    YAML::Node next = cn[part];
    if (!next.IsDefined()) return {};
    n.reset(next);
  }
  if (n.IsNull()) return {};
  if (!n.IsMap()) r.Fail(dotted, "expected a map of named entries");
  std::vector<std::string> keys;
  for (const auto& kv : n) keys.push_back(kv.first.as<std::string>());
  return keys;
}

sim::ScenarioParams Load(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML syntax error: " + e.what());
  }
  const ParamReader r = ParamReader::FromString(text, origin);
  sim::ScenarioParams p;
  r.Get("name", &p.name);
  r.GetOr("description", &p.description);
  int64_t t0_s = p.t0_ns / 1'000'000'000LL;
  r.GetOr("t0_s", &t0_s);
  if (t0_s <= 0 || t0_s > 4'000'000'000LL) r.Fail("t0_s", "must be a positive epoch in seconds");
  p.t0_ns = t0_s * 1'000'000'000LL;
  r.GetOr("initial_rest_s", &p.initial_rest_s);
  r.GetOr("final_rest_s", &p.final_rest_s);

  for (const std::string& k : MapKeys(root, "route", r)) {
    std::vector<double> v;
    r.Get("route." + k, &v);
    if (v.size() != 4) r.Fail("route." + k, "expected [x_m, y_m, speed_mps, stop_s]");
    p.route.push_back({k, v[0], v[1], v[2], v[3]});
  }
  if (p.route.size() < 2) r.Fail("route", "needs at least 2 waypoints");

  sim::TerrainParams& t = p.terrain;
  r.GetOr("terrain.hill_amplitude_m", &t.hill_amplitude_m);
  r.GetOr("terrain.hill_wavelength_min_m", &t.hill_wavelength_min_m);
  r.GetOr("terrain.hill_wavelength_max_m", &t.hill_wavelength_max_m);
  r.GetOr("terrain.hill_components", &t.hill_components);
  r.GetOr("terrain.roughness", &t.roughness);
  r.GetOr("terrain.bump_amplitude_1m_m", &t.bump_amplitude_1m_m);
  r.GetOr("terrain.bump_spectrum_exponent", &t.bump_spectrum_exponent);
  r.GetOr("terrain.bump_wavelength_min_m", &t.bump_wavelength_min_m);
  r.GetOr("terrain.bump_wavelength_max_m", &t.bump_wavelength_max_m);
  r.GetOr("terrain.bump_components", &t.bump_components);
  r.GetOr("terrain.patch_wavelength_m", &t.patch_wavelength_m);
  r.GetOr("terrain.patch_depth", &t.patch_depth);
  for (const std::string& k : MapKeys(root, "terrain.steps", r)) {
    const ParamReader s = r.Child("terrain.steps." + k);
    sim::ElevationStep e;
    s.Get("x_m", &e.x_m);
    s.Get("y_m", &e.y_m);
    s.Get("dir_x", &e.dir_x);
    s.Get("dir_y", &e.dir_y);
    s.Get("drop_m", &e.drop_m);
    s.Get("width_m", &e.width_m);
    t.steps.push_back(e);
  }

  sim::DynamicsParams& d = p.dynamics;
  const char* kDyn = "dynamics.";
  auto dyn = [&](const char* key, double* out) { r.GetOr(std::string(kDyn) + key, out); };
  dyn("wheelbase_m", &d.wheelbase_m);
  dyn("track_m", &d.track_m);
  dyn("imu_height_m", &d.imu_height_m);
  dyn("heave_hz", &d.heave_hz);
  dyn("pitch_hz", &d.pitch_hz);
  dyn("roll_hz", &d.roll_hz);
  dyn("damping_ratio", &d.damping_ratio);
  dyn("roll_per_lat_accel", &d.roll_per_lat_accel);
  dyn("pitch_per_long_accel", &d.pitch_per_long_accel);
  dyn("sideslip_per_lat_accel", &d.sideslip_per_lat_accel);
  dyn("max_lat_accel_mps2", &d.max_lat_accel_mps2);
  dyn("max_accel_mps2", &d.max_accel_mps2);
  dyn("max_decel_mps2", &d.max_decel_mps2);
  dyn("path_smoothing_m", &d.path_smoothing_m);
  dyn("speed_smoothing_s", &d.speed_smoothing_s);

  sim::ImuSimParams& i = p.imu;
  auto imu = [&](const char* key, double* out) { r.GetOr(std::string("imu.") + key, out); };
  imu("clock_offset_s", &i.clock_offset_s);
  imu("clock_drift_ppm", &i.clock_drift_ppm);
  imu("sensor_latency_s", &i.sensor_latency_s);
  imu("bus_bitrate_bps", &i.bus_bitrate_bps);
  imu("rx_jitter_mean_s", &i.rx_jitter_mean_s);
  imu("rx_spike_probability", &i.rx_spike_probability);
  imu("rx_spike_mean_s", &i.rx_spike_mean_s);
  imu("turn_on_bias_scale", &i.turn_on_bias_scale);
  imu("engine_idle_hz", &i.engine_idle_hz);
  imu("engine_hz_per_mps", &i.engine_hz_per_mps);
  imu("engine_accel_idle_mps2", &i.engine_accel_idle_mps2);
  imu("engine_accel_per_mps", &i.engine_accel_per_mps);
  imu("engine_gyro_per_accel", &i.engine_gyro_per_accel);
  imu("shock_rate_per_m", &i.shock_rate_per_m);
  imu("shock_accel_mps2", &i.shock_accel_mps2);
  imu("shock_gyro_per_accel", &i.shock_gyro_per_accel);
  imu("shock_freq_min_hz", &i.shock_freq_min_hz);
  imu("shock_freq_max_hz", &i.shock_freq_max_hz);
  imu("shock_decay_s", &i.shock_decay_s);
  r.GetOr("imu.status_word", &i.status_word);

  sim::LidarOdometryParams& l = p.lidar;
  auto lid = [&](const char* key, double* out) { r.GetOr(std::string("lidar.") + key, out); };
  lid("first_sample_s", &l.first_sample_s);
  lid("jitter_rot_rad", &l.jitter_rot_rad);
  lid("jitter_trans_m", &l.jitter_trans_m);
  lid("step_trans_noise_frac", &l.step_trans_noise_frac);
  lid("rot_walk_rad_per_sqrt_m", &l.rot_walk_rad_per_sqrt_m);
  lid("scale_error_sigma", &l.scale_error_sigma);
  lid("scale_walk_per_sqrt_m", &l.scale_walk_per_sqrt_m);
  lid("yaw_drift_sigma_rad_per_m", &l.yaw_drift_sigma_rad_per_m);
  lid("yaw_drift_walk_rad_per_m_sqrt_m", &l.yaw_drift_walk_rad_per_m_sqrt_m);
  lid("z_drift_sigma", &l.z_drift_sigma);
  lid("tilt_walk_rad_per_sqrt_s", &l.tilt_walk_rad_per_sqrt_s);
  lid("tilt_bound_rad", &l.tilt_bound_rad);
  lid("outlier_rate_per_s", &l.outlier_rate_per_s);
  lid("outlier_trans_m", &l.outlier_trans_m);
  lid("outlier_rot_rad", &l.outlier_rot_rad);
  lid("latency_mean_s", &l.latency_mean_s);
  lid("latency_jitter_s", &l.latency_jitter_s);
  for (const std::string& k : MapKeys(root, "lidar.degradations", r)) {
    const std::string key = "lidar.degradations." + k;
    const ParamReader c = r.Child(key);
    sim::LidarDegradation g;
    g.name = k;
    std::string kind;
    c.Get("kind", &kind);
    if (kind == "under_report") g.kind = sim::LidarDegradation::Kind::kUnderReport;
    else if (kind == "freeze") g.kind = sim::LidarDegradation::Kind::kFreeze;
    else if (kind == "slide") g.kind = sim::LidarDegradation::Kind::kSlide;
    else if (kind == "dropout") g.kind = sim::LidarDegradation::Kind::kDropout;
    else c.Fail("kind", "expected under_report, freeze, slide or dropout, got '" + kind + "'");
    c.Get("t_start_s", &g.t_start_s);
    c.Get("t_end_s", &g.t_end_s);
    if (g.kind == sim::LidarDegradation::Kind::kUnderReport) c.Get("scale", &g.scale);
    if (g.kind == sim::LidarDegradation::Kind::kSlide) c.Get("slide_velocity_mps", &g.slide_velocity_mps);
    l.degradations.push_back(g);
  }

  for (const std::string& k : MapKeys(root, "radar_scene", r)) {
    double v = 0.0;
    r.Get("radar_scene." + k, &v);
    p.radar_scene[k] = v;
  }

  LoadCalibrationError(r, &p.calibration_error);

  r.Finish();  // unknown keys (typos) first: they would otherwise surface as odd defaults
  if (Status s = p.Validate(); !s) {
    // Validation reasons start with the key they concern ("lidar.latency_jitter_s: ...").
    throw ConfigError(origin + ": key " + s.reason);
  }
  return p;
}

}  // namespace

sim::ScenarioParams LoadScenarioString(const std::string& yaml, const std::string& origin) {
  return Load(yaml, origin);
}

sim::ScenarioParams LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return Load(ss.str(), path);
}

}  // namespace roamer::config
