#pragma once
// The supervisor's keys (config/supervisor.yaml, map `supervisor:`) as one parameter table
// (roamer/core/param_table.h); no DDS here, so roamer_config_doc documents it.
#include "roamer/config/param_reader.h"
#include "roamer/core/param_table.h"
#include "roamer/supervision/lidar_consistency.h"
#include "roamer/supervision/sensor_monitor.h"
#include "roamer/supervision/stamp_skew.h"

namespace roamer {

struct SupervisorParams {
  double publish_period_s = 0.05;      ///< SensorStatus period (also published on every change)
  double replay_rate_factor = 1.0;     ///< host time → sample time when the IMU is silent (1 live)
  double state_backup_period_s = 0.1;  ///< roamer/state_backup republish period
  /// The supervisor's own loop (every ~5 ms) running later than this means the host starves it:
  /// for 1 s, silence makes a sensor LATE, not a dropout, until its silent_timeout_s [s].
  double starved_after_s = 0.1;
  supervision::SensorMonitorParams lidar{0.25, 5, 2.0};
  supervision::SensorMonitorParams radar{0.2, 10, 2.0};
  supervision::SensorMonitorParams imu{0.05, 40, 2.0};
  supervision::SensorMonitorParams state{0.1, 40, 2.0};
  bool lidar_consistency_enabled = true;
  supervision::LidarConsistencyParams lidar_consistency;
  double radar_min_valid_fraction = 0.3;  ///< below this share of valid beams while moving: degraded
  double radar_valid_window_s = 2.0;
  double radar_min_speed_mps = 2.0;       ///< the radar check needs the vehicle moving
  supervision::StampSkewParams stamp_skew;  ///< clock check of radar and LiDAR stamps
};

/// Keys relative to `supervisor:`: the loop's periods, one monitor map per sensor (lidar, radar,
/// imu, state), lidar_consistency, radar_quality and stamp_skew.
const ParamTable<SupervisorParams>& SupervisorParamTable();

/// Reads and validates `supervisor:` of the whole service file; throws ConfigError naming the key.
SupervisorParams LoadSupervisorParams(const config::ParamReader& cfg);

}  // namespace roamer
