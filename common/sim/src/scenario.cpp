#include "roamer/sim/scenario.h"

#include <cctype>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <string>

namespace roamer::sim {
namespace {

using KV = std::pair<const char*, double>;

bool Finite(double v) { return std::isfinite(v); }
Status Err(const std::string& key, const std::string& why) { return Status::Error(key + ": " + why); }

}  // namespace

const char* ToString(LidarDegradation::Kind k) {
  switch (k) {
    case LidarDegradation::Kind::kUnderReport: return "under_report";
    case LidarDegradation::Kind::kFreeze: return "freeze";
    case LidarDegradation::Kind::kSlide: return "slide";
    case LidarDegradation::Kind::kDropout: return "dropout";
  }
  return "unknown";
}

Status TerrainParams::Validate() const {
  if (!(hill_amplitude_m >= 0.0) || !Finite(hill_amplitude_m)) return Err("terrain.hill_amplitude_m", "must be ≥ 0");
  if (!(hill_wavelength_min_m > 0.0 && hill_wavelength_max_m >= hill_wavelength_min_m))
    return Err("terrain.hill_wavelength_min_m", "need 0 < min ≤ max");
  if (hill_components < 0 || hill_components > 64) return Err("terrain.hill_components", "must be in [0, 64]");
  if (!(roughness >= 0.0 && roughness <= 10.0)) return Err("terrain.roughness", "must be in [0, 10]");
  if (!(bump_amplitude_1m_m >= 0.0 && bump_amplitude_1m_m < 0.2)) return Err("terrain.bump_amplitude_1m_m", "must be in [0, 0.2) m");
  if (!Finite(bump_spectrum_exponent) || std::abs(bump_spectrum_exponent) > 3.0)
    return Err("terrain.bump_spectrum_exponent", "must be in [-3, 3]");
  if (!(bump_wavelength_min_m >= 0.2 && bump_wavelength_max_m >= bump_wavelength_min_m))
    return Err("terrain.bump_wavelength_min_m", "need 0.2 m ≤ min ≤ max (shorter bumps alias on the 400 Hz truth grid)");
  if (bump_components < 0 || bump_components > 256) return Err("terrain.bump_components", "must be in [0, 256]");
  if (!(patch_wavelength_m > 1.0)) return Err("terrain.patch_wavelength_m", "must be > 1 m");
  if (!(patch_depth >= 0.0 && patch_depth <= 1.0)) return Err("terrain.patch_depth", "must be in [0, 1]");
  for (size_t i = 0; i < steps.size(); ++i) {
    const ElevationStep& s = steps[i];
    const std::string k = "terrain.steps[" + std::to_string(i) + "]";
    if (!Finite(s.x_m) || !Finite(s.y_m) || !Finite(s.drop_m)) return Err(k, "non-finite value");
    if (!(std::hypot(s.dir_x, s.dir_y) > 1e-6)) return Err(k + ".dir", "direction must be non-zero");
    if (!(s.width_m >= 2.0)) return Err(k + ".width_m", "must be ≥ 2 m");
  }
  return Status::Ok();
}

Status DynamicsParams::Validate() const {
  if (!(wheelbase_m > 0.5 && wheelbase_m < 10.0)) return Err("dynamics.wheelbase_m", "must be in (0.5, 10) m");
  if (!(track_m > 0.5 && track_m < 5.0)) return Err("dynamics.track_m", "must be in (0.5, 5) m");
  if (!(imu_height_m > 0.0 && imu_height_m < 5.0)) return Err("dynamics.imu_height_m", "must be in (0, 5) m");
  for (auto [k, v] : std::initializer_list<KV>{{"dynamics.heave_hz", heave_hz},
                      {"dynamics.pitch_hz", pitch_hz}, {"dynamics.roll_hz", roll_hz}})
    if (!(v > 0.2 && v < 20.0)) return Err(k, "must be in (0.2, 20) Hz");
  if (!(damping_ratio > 0.05 && damping_ratio <= 2.0)) return Err("dynamics.damping_ratio", "must be in (0.05, 2]");
  for (auto [k, v] : std::initializer_list<KV>{{"dynamics.roll_per_lat_accel", roll_per_lat_accel},
                      {"dynamics.pitch_per_long_accel", pitch_per_long_accel},
                      {"dynamics.sideslip_per_lat_accel", sideslip_per_lat_accel}})
    if (!(std::abs(v) < 0.1)) return Err(k, "must be in (-0.1, 0.1) rad/(m/s²)");
  if (!(max_lat_accel_mps2 > 0.5 && max_lat_accel_mps2 < 15.0)) return Err("dynamics.max_lat_accel_mps2", "must be in (0.5, 15)");
  if (!(max_accel_mps2 > 0.1 && max_accel_mps2 < 15.0)) return Err("dynamics.max_accel_mps2", "must be in (0.1, 15)");
  if (!(max_decel_mps2 > 0.1 && max_decel_mps2 < 15.0)) return Err("dynamics.max_decel_mps2", "must be in (0.1, 15)");
  if (!(path_smoothing_m >= 0.0 && path_smoothing_m <= 50.0)) return Err("dynamics.path_smoothing_m", "must be in [0, 50] m");
  if (!(speed_smoothing_s >= 0.1 && speed_smoothing_s <= 5.0)) return Err("dynamics.speed_smoothing_s", "must be in [0.1, 5] s");
  return Status::Ok();
}

Status ImuSimParams::Validate() const {
  if (!(clock_offset_s >= 0.0 && clock_offset_s < 4.0e5)) return Err("imu.clock_offset_s", "must be in [0, 4e5) s (u32 100 µs ticks)");
  if (!(std::abs(clock_drift_ppm) <= 1000.0)) return Err("imu.clock_drift_ppm", "must be within ±1000 ppm");
  if (!(sensor_latency_s >= 0.0 && sensor_latency_s < 0.1)) return Err("imu.sensor_latency_s", "must be in [0, 0.1) s");
  if (!(bus_bitrate_bps >= 1e4 && bus_bitrate_bps <= 8e6)) return Err("imu.bus_bitrate_bps", "must be in [1e4, 8e6]");
  if (!(rx_jitter_mean_s >= 0.0 && rx_jitter_mean_s < 0.01)) return Err("imu.rx_jitter_mean_s", "must be in [0, 0.01) s");
  if (!(rx_spike_probability >= 0.0 && rx_spike_probability <= 0.1)) return Err("imu.rx_spike_probability", "must be in [0, 0.1]");
  if (!(rx_spike_mean_s >= 0.0 && rx_spike_mean_s < 0.1)) return Err("imu.rx_spike_mean_s", "must be in [0, 0.1) s");
  if (!(turn_on_bias_scale >= 0.0 && turn_on_bias_scale <= 100.0)) return Err("imu.turn_on_bias_scale", "must be in [0, 100]");
  if (!(engine_idle_hz > 0.0 && engine_idle_hz < 150.0)) return Err("imu.engine_idle_hz", "must be in (0, 150) Hz");
  if (!(engine_hz_per_mps >= 0.0 && engine_hz_per_mps < 10.0)) return Err("imu.engine_hz_per_mps", "must be in [0, 10)");
  for (auto [k, v] : std::initializer_list<KV>{{"imu.engine_accel_idle_mps2", engine_accel_idle_mps2},
                      {"imu.engine_accel_per_mps", engine_accel_per_mps},
                      {"imu.engine_gyro_per_accel", engine_gyro_per_accel},
                      {"imu.shock_rate_per_m", shock_rate_per_m},
                      {"imu.shock_accel_mps2", shock_accel_mps2},
                      {"imu.shock_gyro_per_accel", shock_gyro_per_accel}})
    if (!(v >= 0.0 && v < 50.0)) return Err(k, "must be in [0, 50)");
  if (!(shock_freq_min_hz > 0.0 && shock_freq_max_hz >= shock_freq_min_hz && shock_freq_max_hz < 200.0))
    return Err("imu.shock_freq_min_hz", "need 0 < min ≤ max < 200 Hz (Nyquist of 400 Hz)");
  if (!(shock_decay_s > 0.001 && shock_decay_s < 1.0)) return Err("imu.shock_decay_s", "must be in (0.001, 1) s");
  return Status::Ok();
}

Status LidarOdometryParams::Validate() const {
  if (!(first_sample_s >= 0.0 && first_sample_s < 1.0)) return Err("lidar.first_sample_s", "must be in [0, 1) s");
  for (auto [k, v] : std::initializer_list<KV>{{"lidar.jitter_rot_rad", jitter_rot_rad},
                      {"lidar.jitter_trans_m", jitter_trans_m},
                      {"lidar.step_trans_noise_frac", step_trans_noise_frac},
                      {"lidar.rot_walk_rad_per_sqrt_m", rot_walk_rad_per_sqrt_m},
                      {"lidar.scale_error_sigma", scale_error_sigma},
                      {"lidar.scale_walk_per_sqrt_m", scale_walk_per_sqrt_m},
                      {"lidar.yaw_drift_sigma_rad_per_m", yaw_drift_sigma_rad_per_m},
                      {"lidar.yaw_drift_walk_rad_per_m_sqrt_m", yaw_drift_walk_rad_per_m_sqrt_m},
                      {"lidar.z_drift_sigma", z_drift_sigma},
                      {"lidar.tilt_walk_rad_per_sqrt_s", tilt_walk_rad_per_sqrt_s},
                      {"lidar.tilt_bound_rad", tilt_bound_rad},
                      {"lidar.outlier_rate_per_s", outlier_rate_per_s},
                      {"lidar.outlier_trans_m", outlier_trans_m},
                      {"lidar.outlier_rot_rad", outlier_rot_rad}})
    if (!(v >= 0.0 && v < 10.0)) return Err(k, "must be in [0, 10)");
  if (!(latency_mean_s >= 0.0 && latency_mean_s < 1.0)) return Err("lidar.latency_mean_s", "must be in [0, 1) s");
  if (!(latency_jitter_s >= 0.0 && latency_jitter_s <= latency_mean_s))
    return Err("lidar.latency_jitter_s", "must be in [0, latency_mean_s] (latency never negative)");
  for (const LidarDegradation& d : degradations) {
    const std::string k = "lidar.degradations." + d.name;
    if (!(d.t_start_s >= 0.0 && d.t_end_s > d.t_start_s)) return Err(k, "need 0 ≤ t_start_s < t_end_s");
    if (d.kind == LidarDegradation::Kind::kUnderReport && !(d.scale >= 0.0 && d.scale <= 2.0))
      return Err(k + ".scale", "must be in [0, 2]");
    if (!d.slide_velocity_mps.allFinite() || d.slide_velocity_mps.norm() > 20.0)
      return Err(k + ".slide_velocity_mps", "must be finite and below 20 m/s");
  }
  return Status::Ok();
}

Status ScenarioParams::Validate() const {
  if (name.empty()) return Err("name", "must not be empty");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      return Err("name", "only letters, digits, '_' and '-' (it names dataset folders)");
  if (t0_ns <= 0) return Err("t0_s", "must be > 0 (host epoch)");
  if (!(initial_rest_s >= 0.0 && initial_rest_s <= 60.0)) return Err("initial_rest_s", "must be in [0, 60] s");
  if (!(final_rest_s >= 0.0 && final_rest_s <= 60.0)) return Err("final_rest_s", "must be in [0, 60] s");
  if (route.size() < 2) return Err("route", "needs at least 2 waypoints");
  for (size_t i = 0; i < route.size(); ++i) {
    const RouteWaypoint& w = route[i];
    const std::string k = "route." + w.name;
    if (!Finite(w.x_m) || !Finite(w.y_m) || std::abs(w.x_m) > 1e5 || std::abs(w.y_m) > 1e5)
      return Err(k, "coordinates must be finite and within 100 km");
    if (!(w.speed_mps >= 0.0 && w.speed_mps <= 40.0)) return Err(k, "speed must be in [0, 40] m/s");
    if (!(w.stop_s >= 0.0 && w.stop_s <= 600.0)) return Err(k, "stop must be in [0, 600] s");
    if (i > 0 && std::hypot(w.x_m - route[i - 1].x_m, w.y_m - route[i - 1].y_m) < 1.0)
      return Err(k, "closer than 1 m to the previous waypoint");
    if (i > 0 && i + 1 < route.size() && w.stop_s == 0.0 && w.speed_mps <= 0.0)
      return Err(k, "an intermediate waypoint needs speed > 0 or a stop");
  }
  if (Status s = terrain.Validate(); !s) return s;
  if (Status s = dynamics.Validate(); !s) return s;
  if (Status s = imu.Validate(); !s) return s;
  if (Status s = lidar.Validate(); !s) return s;
  for (const auto& [k, v] : radar_scene)
    if (!Finite(v)) return Err("radar_scene." + k, "must be finite");
  if (Status s = calibration_error.Validate(); !s) return s;
  return Status::Ok();
}

}  // namespace roamer::sim
