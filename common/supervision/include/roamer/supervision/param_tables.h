#pragma once
// The parameter tables (roamer/core/param_table.h) of the supervision core: one sensor monitor,
// the LiDAR consistency check and the stamp skew check (keys relative to each one's map in
// config/supervisor.yaml). Each Validate() checks its table's ranges, then the relations.
#include "roamer/core/param_table.h"
#include "roamer/supervision/lidar_consistency.h"
#include "roamer/supervision/sensor_monitor.h"
#include "roamer/supervision/stamp_skew.h"

namespace roamer::supervision {

const ParamTable<SensorMonitorParams>& SensorMonitorParamTable();
const ParamTable<LidarConsistencyParams>& LidarConsistencyParamTable();
const ParamTable<StampSkewParams>& StampSkewParamTable();

}  // namespace roamer::supervision
