#include "roamer/config/scenario_yaml.h"

#include "roamer/config/param_table_yaml.h"
#include "roamer/sim/param_tables.h"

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
  LoadTable(r, sim::ScenarioParamTable(), &p);

  // The named collections are lists of entries, not parameters: read here, checked by Validate.
  for (const std::string& k : MapKeys(root, "route", r)) {
    std::vector<double> v;
    r.Get("route." + k, &v);
    if (v.size() != 4) r.Fail("route." + k, "expected [x_m, y_m, speed_mps, stop_s]");
    p.route.push_back({k, v[0], v[1], v[2], v[3]});
  }
  if (p.route.size() < 2) r.Fail("route", "needs at least 2 waypoints");

  sim::TerrainParams& t = p.terrain;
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

  sim::LidarOdometryParams& l = p.lidar;
  for (const std::string& k : MapKeys(root, "lidar.degradations", r)) {
    const std::string key = "lidar.degradations." + k;
    const ParamReader c = r.Child(key);
    sim::LidarDegradation g;
    g.name = k;
    std::string kind;
    c.Get("kind", &kind);
    if (!EnumFromName(kind, &g.kind))
      c.Fail("kind", "expected one of " + EnumChoices<sim::LidarDegradation::Kind>() + ", got '" + kind + "'");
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
