#include "roamer/sim/scenario.h"

#include "roamer/sim/param_tables.h"

#include <cctype>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <string>

namespace roamer::sim {
namespace {

bool Finite(double v) { return std::isfinite(v); }
Status Err(const std::string& key, const std::string& why) { return Status::Error(key + ": " + why); }

}  // namespace

const char* ToString(LidarDegradation::Kind k) { return EnumName(k); }

/// The table's first range violation with its keys under `prefix` ("terrain.").
template <class P>
Status Ranges(const ParamTable<P>& table, const P& p, const std::string& prefix) {
  if (Status s = CheckRanges(table, p); !s) return Status::Error(prefix + s.reason);
  return Status::Ok();
}

Status TerrainParams::Validate() const {
  if (Status s = Ranges(TerrainParamTable(), *this, "terrain."); !s) return s;
  if (!(hill_wavelength_max_m >= hill_wavelength_min_m))
    return Err("terrain.hill_wavelength_max_m", "must be >= hill_wavelength_min_m");
  if (!(bump_wavelength_max_m >= bump_wavelength_min_m))
    return Err("terrain.bump_wavelength_max_m", "must be >= bump_wavelength_min_m");
  for (size_t i = 0; i < steps.size(); ++i) {
    const ElevationStep& s = steps[i];
    const std::string k = "terrain.steps[" + std::to_string(i) + "]";
    if (!Finite(s.x_m) || !Finite(s.y_m) || !Finite(s.drop_m)) return Err(k, "non-finite value");
    if (!(std::hypot(s.dir_x, s.dir_y) > 1e-6)) return Err(k + ".dir", "direction must be non-zero");
    if (!(s.width_m >= 2.0)) return Err(k + ".width_m", "must be ≥ 2 m");
  }
  return Status::Ok();
}
Status DynamicsParams::Validate() const { return Ranges(DynamicsParamTable(), *this, "dynamics."); }
Status ImuSimParams::Validate() const {
  if (Status s = Ranges(ImuSimParamTable(), *this, "imu."); !s) return s;
  if (!(shock_freq_max_hz >= shock_freq_min_hz)) return Err("imu.shock_freq_max_hz", "must be >= shock_freq_min_hz");
  return Status::Ok();
}
Status LidarOdometryParams::Validate() const {
  if (Status s = Ranges(LidarOdometryParamTable(), *this, "lidar."); !s) return s;
  if (!(latency_jitter_s <= latency_mean_s))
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
  if (Status s = CheckRanges(ScenarioParamTable(), *this); !s) return s;  // every table key, nested ones too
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
