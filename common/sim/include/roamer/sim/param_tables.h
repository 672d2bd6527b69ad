#pragma once
// The parameter tables (roamer/core/param_table.h) of the simulator: the scenario file
// (config/scenarios/*.yaml; keys relative to its root) and the radar scene model (the radar
// simulation file; keys relative to its root). The scenario's named collections (route
// waypoints, terrain.steps, lidar.degradations) and its radar_scene pass-through map are lists
// of entries, not parameters: the loader reads them and ScenarioParams::Validate checks them.
#include <cstdint>
#include <string>

#include "roamer/core/param_table.h"
#include "roamer/sim/radar_scene.h"
#include "roamer/sim/scenario.h"

namespace roamer {
template <>
struct EnumNames<sim::RadarWindow> {
  static constexpr std::pair<sim::RadarWindow, const char*> kValues[] = {{sim::RadarWindow::kHann, "hann"},
                                                                         {sim::RadarWindow::kTaylor, "taylor"}};
};
template <>
struct EnumNames<sim::LidarDegradation::Kind> {
  static constexpr std::pair<sim::LidarDegradation::Kind, const char*> kValues[] = {
      {sim::LidarDegradation::Kind::kUnderReport, "under_report"},
      {sim::LidarDegradation::Kind::kFreeze, "freeze"},
      {sim::LidarDegradation::Kind::kSlide, "slide"},
      {sim::LidarDegradation::Kind::kDropout, "dropout"}};
};
}  // namespace roamer

namespace roamer::sim {

/// The drive's start epoch: whole seconds in the file, nanoseconds in ScenarioParams::t0_ns;
/// (0, 4e9] s (a positive epoch before 2096).
struct EpochSecondsCodec {
  static std::string Format(int64_t t_ns);
  static bool Parse(const std::string& text, int64_t* t_ns);
  static const char* Choices() { return "(0, 4e9] s"; }
  static const char* Expected() { return "a positive epoch in whole seconds up to 4e9"; }
};

const ParamTable<TerrainParams>& TerrainParamTable();
const ParamTable<DynamicsParams>& DynamicsParamTable();
const ParamTable<ImuSimParams>& ImuSimParamTable();
const ParamTable<LidarOdometryParams>& LidarOdometryParamTable();
const ParamTable<ScenarioParams>& ScenarioParamTable();
/// One reflector kind (keys relative to `objects.<kind>`).
const ParamTable<ObjectKindParams>& ObjectKindParamTable();
const ParamTable<RadarSimParams>& RadarSimParamTable();

}  // namespace roamer::sim
