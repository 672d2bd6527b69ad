#pragma once
// Writes one dataset folder from a scenario, the vehicle and a seed: runs the drive, the IMU and
// CAN bus model, the LiDAR odometry model and the radar scene generator, writes the files and
// then the manifest (last, so an interrupted write leaves no valid dataset). Deterministic:
// same inputs → byte-identical folder.
#include <cstdint>
#include <map>
#include <string>

#include "roamer/core/status.h"
#include "roamer/core/vehicle.h"
#include "roamer/sim/drive.h"
#include "roamer/sim/radar_scene.h"
#include "roamer/sim/scenario.h"

namespace roamer::dataset {

struct DatasetWriteOptions {
  std::string out_dir;             ///< created if missing; an old manifest there is removed first
  std::string scenario_file;       ///< copied verbatim as scenario.yaml
  std::string vehicle_file;        ///< copied verbatim as vehicle.yaml
  uint64_t seed = 1;
  std::string can_iface = "can0";  ///< interface name in the candump lines
  std::string generator = "roamer_sim 0.1.0";
};

struct DatasetWriteReport {
  sim::DriveStats stats;
  uint64_t imu_samples = 0;
  uint64_t can_frames = 0;
  uint64_t lidar_samples = 0;
  uint64_t lidar_outliers = 0;
  uint64_t radar_static_reflectors = 0;
  uint64_t radar_moving_reflectors = 0;
};

/// Applies the scenario's radar_scene numbers to the radar model defaults. Known keys:
/// rock/bush/tree_density_per_m2, post_spacing_m, movers_per_minute, object_corridor_m,
/// trail_clear_half_width_m, interference_probability. Unknown keys are an error.
Status ApplyRadarSceneOverrides(const std::map<std::string, double>& overrides, sim::RadarSimParams* p);

Result<DatasetWriteReport> WriteDataset(const sim::ScenarioParams& scenario, const VehicleParams& vehicle,
                                        const DatasetWriteOptions& options);

}  // namespace roamer::dataset
