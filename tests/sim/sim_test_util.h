#pragma once
// Shared helpers of the simulator tests: the checked-in scenarios and vehicle.
#include <string>

#include "roamer/config/scenario_yaml.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/sim/drive.h"

namespace roamer::sim::test {

inline std::string ScenarioPath(const std::string& name) {
  return std::string(ROAMER_CONFIG_DIR) + "/scenarios/" + name + ".yaml";
}
inline std::string VehiclePath() { return std::string(ROAMER_CONFIG_DIR) + "/vehicle.yaml"; }
inline ScenarioParams LoadScenario(const std::string& name) { return config::LoadScenarioFile(ScenarioPath(name)); }
inline VehicleParams LoadVehicle() { return config::LoadVehicleFile(VehiclePath()); }
inline Drive BuildDrive(const std::string& name, uint64_t seed = 1) {
  auto d = Drive::Build(LoadScenario(name), LoadVehicle(), seed);
  if (!d) throw std::runtime_error(d.reason);
  return *d;
}

}  // namespace roamer::sim::test
