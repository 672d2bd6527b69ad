#pragma once
// The parameter tables (roamer/core/param_table.h) of the vehicle file (roamer/core/vehicle.h).
#include "roamer/core/param_table.h"
#include "roamer/core/vehicle.h"

namespace roamer {

/// config/vehicle.yaml's scalar keys (relative to the file's root; every one required but the
/// IMU's measurement ranges). The extrinsics extrinsics.T_imu_radar / T_imu_lidar are structured
/// values ({translation_m: [x, y, z], rotation_rpy_deg | rotation_quat_wxyz: [...]}), read as
/// poses by the loader and checked as rigid transforms by Validate, so they are not rows.
const ParamTable<VehicleParams>& VehicleParamTable();
const ParamTable<ImuNoiseSpec>& ImuNoiseSpecParamTable();
const ParamTable<RadarWaveform>& RadarWaveformParamTable();
const ParamTable<RadarSweep>& RadarSweepParamTable();

}  // namespace roamer
