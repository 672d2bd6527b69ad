#include "roamer/config/radar_sim_yaml.h"

#include "roamer/config/param_table_yaml.h"
#include "roamer/sim/param_tables.h"

#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

namespace roamer::config {

namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

sim::RadarSimParams LoadRadarSim(const ParamReader& r) {
  sim::RadarSimParams p;
  LoadTable(r, sim::RadarSimParamTable(), &p);
  ValidateOrFail(r, p);
  return p;
}

sim::RadarSimParams LoadRadarSimFile(const std::string& path) {
  const ParamReader r = ParamReader::FromFile(path);
  sim::RadarSimParams p = LoadRadarSim(r);
  r.Finish();
  return p;
}

sim::RadarSimParams LoadRadarSimString(const std::string& yaml, const std::string& origin) {
  const ParamReader r = ParamReader::FromString(yaml, origin);
  sim::RadarSimParams p = LoadRadarSim(r);
  r.Finish();
  return p;
}

std::string RadarSimToYaml(const sim::RadarSimParams& in) {
  // Nested maps from the table's dotted keys, in a stable (sorted) order; numbers with all 17
  // digits so that the file reads back to the same doubles.
  std::map<std::string, std::string> flat;
  for (const Param<sim::RadarSimParams>& row : sim::RadarSimParamTable()) {
    const double v = ParamNumber(row, in);
    const bool is_double = std::holds_alternative<std::function<double&(sim::RadarSimParams&)>>(row.ref);
    flat[row.key] = is_double ? Num(v) : ParamValueText(row, in);
  }
  std::ostringstream os;
  std::vector<std::string> open;
  for (const auto& [key, value] : flat) {
    std::vector<std::string> parts;
    std::stringstream ss(key);
    for (std::string s; std::getline(ss, s, '.');) parts.push_back(s);
    size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (size_t i = common; i + 1 < parts.size(); ++i) {
      os << std::string(2 * i, ' ') << parts[i] << ":\n";
      open.push_back(parts[i]);
    }
    os << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << value << "\n";
  }
  return os.str();
}

}  // namespace roamer::config
