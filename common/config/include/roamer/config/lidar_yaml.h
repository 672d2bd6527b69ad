#pragma once
// config/lidar_bridge.yaml → the LiDAR odometry bridge's Params (source, chain, covariance,
// withholding). The extrinsics T_imu_lidar come from the vehicle file, never from this one.
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/core/vehicle.h"
#include "roamer/lidar/chain.h"
#include "roamer/lidar/source_params.h"

namespace roamer::config {

struct LidarBridgeParams {
  lidar::LidarSourceParams source;  ///< where poses come from
  lidar::LidarChainParams chain;    ///< chain, covariance, withholding; T_imu_lidar from vehicle
  double wait_for_subscribers_s = 0.0;  ///< before replaying, wait this long for a reader [s]
  bool stop_at_end = true;              ///< file source: the service stops after the last pose
  Status Validate() const;
};

/// Every key of config/lidar_bridge.yaml besides `service:` (keys relative to the file's root):
/// bridge.*, source.* and the chain's covariance.* / chain.* / withhold.*.
const ParamTable<LidarBridgeParams>& LidarBridgeParamTable();

/// Fills the bridge Params from `r` (rooted at the bridge file; its `service:` map belongs to the
/// service skeleton and is not read here) and the extrinsics/LiDAR rate from `vehicle`. A relative
/// source.file.path is resolved against `base_dir`. Throws ConfigError naming file and key.
LidarBridgeParams LoadLidarBridge(const ParamReader& r, const VehicleParams& vehicle,
                                  const std::string& base_dir);
/// Loads and Finish()es a whole bridge file (its `service:` keys included) with the vehicle file
/// `vehicle_path` (default: vehicle.yaml beside it, as the service skeleton does).
LidarBridgeParams LoadLidarBridgeFile(const std::string& path,
                                      const std::string& vehicle_path = "");

}  // namespace roamer::config
