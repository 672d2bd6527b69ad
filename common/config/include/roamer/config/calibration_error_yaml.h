#pragma once
// Loader of a scenario's `calibration_error:` block (roamer/sim/calibration_error.h):
//
//   calibration_error:
//     radar_rpy_deg: [0, 0, 2.0]        # true R_imu_radar = nominal · Rz(y) Ry(p) Rx(r)
//     radar_time_offset_s: 0.025        # a beam stamped t was taken at t − offset
//     radar_time_drift_s_per_s: 0.0     # optional: offset(t) = offset + drift · t
//     lidar_time_offset_s: 0.040        # a LiDAR pose stamped t was registered at t − offset
//     lidar_time_drift_s_per_s: 0.0
//
// Every key is optional (default 0); unknown keys are rejected by the scenario reader's Finish(),
// ranges by CalibrationError::Validate.
#include "roamer/config/param_reader.h"
#include "roamer/sim/calibration_error.h"

namespace roamer::config {

/// Reads the block under `calibration_error` of the scenario reader `r` (absent: no error).
/// Throws ConfigError naming the key on a wrong type or an out-of-range value.
void LoadCalibrationError(const ParamReader& r, sim::CalibrationError* out);

}  // namespace roamer::config
