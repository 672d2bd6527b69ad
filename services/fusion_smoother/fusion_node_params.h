#pragma once
// The fusion smoother service's own keys (config/fusion_smoother.yaml, map `node:`) as one
// parameter table (roamer/core/param_table.h); no DDS here, so roamer_config_doc documents it.
// The estimator's keys (map `smoother:`) are SmootherParamTable's.
#include <cstdint>
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/core/param_table.h"

namespace roamer {

struct FusionNodeParams {
  std::string record_inputs;        ///< input log path ("" = off): exact replay offline
  bool use_prior_state = true;      ///< restart in motion from the supervisor's state backup
  double max_prior_age_s = 3.0;     ///< a backup older than this (vs the newest IMU sample) is ignored
  bool follow_sensor_status = true; ///< react to the supervisor's LiDAR/radar status
  /// Publish the 400 Hz State from the IMU callback, propagated from the newest optimised node,
  /// so that a solve on the main thread never delays it (false: publish from inside the solver
  /// loop, exactly the offline runner's IMU-rate output).
  bool output_thread = true;
  /// Input events waiting for the solver thread beyond this are dropped and counted (IMU, LiDAR,
  /// radar; status and prior events get 256 more places) (~2 s of input at 470 events/s).
  uint32_t max_input_queue = 1000;
  double status_period_s = 0.1;     ///< roamer/estimator_status period [s]
};

/// Keys relative to `node:`.
const ParamTable<FusionNodeParams>& FusionNodeParamTable();

/// Reads and validates `node:` of the whole service file; throws ConfigError naming the key.
FusionNodeParams LoadFusionNodeParams(const config::ParamReader& cfg);

}  // namespace roamer
