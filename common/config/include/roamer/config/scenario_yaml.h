#pragma once
// Loader of simulator scenarios (config/scenarios/*.yaml) into roamer::sim::ScenarioParams.
// Every key except `name` and `route` is optional and keeps the in-class default; unknown keys
// are an error. Ordered lists are maps whose keys name the entries, in file order:
//
//   route:                      # name: [x_m, y_m, speed_mps, stop_s], driven in this order
//     start: [0, 0, 0, 0]
//     loop_east: [60, 5, 8, 0]
//   terrain:
//     steps:
//       upper_to_lower: {x_m: 0, y_m: -60, dir_x: 0, dir_y: -1, drop_m: 6, width_m: 25}
//   lidar:
//     degradations:
//       featureless: {kind: under_report, t_start_s: 45, t_end_s: 65, scale: 0.3}
//       # kind: under_report | freeze | slide (slide_velocity_mps: [vx, vy, vz]) | dropout
//   radar_scene: {rock_density_per_m2: 0.004}   # numbers, passed through to the radar scene
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/sim/scenario.h"

namespace roamer::config {

/// Loads, validates and Finish()es a scenario file; throws ConfigError naming file and key.
sim::ScenarioParams LoadScenarioFile(const std::string& path);
/// The same from YAML text (`origin` names it in errors).
sim::ScenarioParams LoadScenarioString(const std::string& yaml, const std::string& origin);

}  // namespace roamer::config
