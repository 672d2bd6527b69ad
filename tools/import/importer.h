#pragma once
// roamer_import's run: one bag → one dataset folder of origin "import" (common/dataset/README.md):
//   imu_samples.log      the IMU as estimator input lines (SI, the project's IMU frame FLU)
//   imu.candump          the same samples as Xsens MTi CAN frames (for the IMU/CAN reader)
//   lidar_odometry.tum   T_odom_child of the odometry topic (child in the IMU frame: T_imu_lidar)
//   radar_points.csv     the point-cloud scans, range rate in the project's sign
//   truth.tum / truth_velocity.csv   from the ground-truth topics, when mapped
//   vehicle.yaml         the base vehicle file with the map's T_imu_radar / T_imu_lidar
//   import_map.yaml      verbatim copy of the mapping file
//   manifest.yaml        origin: import, the source file with size and FNV-1a-64, the mapping,
//                        per-topic counts and drops (written last)
// A message that does not decode stops the import with an error naming topic and index; points
// with a NaN coordinate or speed and IMU samples with non-finite values or a repeated stamp are
// dropped and counted in the manifest.
#include <cstdint>
#include <functional>
#include <string>

#include "import_map.h"
#include "roamer/core/status.h"

namespace roamer::import {

struct ImportOptions {
  std::string bag_file;
  std::string map_file;
  std::string out_dir;
  std::string default_vehicle;  ///< used when the map has no `vehicle`
  /// Called with (messages done, total) about every 5 % (progress line).
  std::function<void(uint64_t, uint64_t)> progress;
};

struct ImportReport {
  std::string format;
  uint64_t imu = 0, imu_dropped = 0;
  uint64_t lidar = 0;
  uint64_t radar_scans = 0, radar_points = 0, radar_points_dropped = 0;
  uint64_t truth_poses = 0, truth_twists = 0, truth_twists_unmatched = 0;
  double duration_s = 0.0;
};

Result<ImportReport> RunImport(const ImportOptions& o);

}  // namespace roamer::import
