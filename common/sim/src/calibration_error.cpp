#include "roamer/sim/calibration_error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace roamer::sim {

Status CalibrationError::Validate() const {
  const char* axes[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(radar_rpy_deg[i]) <= 10.0))
      return Status::Error(std::string("calibration_error.radar_rpy_deg: ") + axes[i] + " must be within ±10 deg");
  if (!(std::abs(radar_time_offset_s) <= 0.5))
    return Status::Error("calibration_error.radar_time_offset_s: must be within ±0.5 s");
  if (!(std::abs(lidar_time_offset_s) <= 0.5))
    return Status::Error("calibration_error.lidar_time_offset_s: must be within ±0.5 s");
  if (!(std::abs(radar_time_drift_s_per_s) <= 1e-3))
    return Status::Error("calibration_error.radar_time_drift_s_per_s: must be within ±1e-3 s/s");
  if (!(std::abs(lidar_time_drift_s_per_s) <= 1e-3))
    return Status::Error("calibration_error.lidar_time_drift_s_per_s: must be within ±1e-3 s/s");
  return Status::Ok();
}

bool CalibrationError::Any() const {
  return !radar_rpy_deg.isZero(0.0) || radar_time_offset_s != 0.0 || radar_time_drift_s_per_s != 0.0 ||
         lidar_time_offset_s != 0.0 || lidar_time_drift_s_per_s != 0.0;
}

Pose3 CalibrationError::TrueImuRadar(const Pose3& T_imu_radar_nominal) const {
  const double k = M_PI / 180.0;
  Pose3 T = T_imu_radar_nominal;
  T.R = T_imu_radar_nominal.R * FromRollPitchYaw(k * radar_rpy_deg.x(), k * radar_rpy_deg.y(), k * radar_rpy_deg.z());
  return T;
}

double CalibrationError::RadarTakenAt(double t_s, double duration_s) const {
  return std::clamp(t_s - RadarOffsetAt(t_s), 0.0, duration_s);
}

double CalibrationError::LidarTakenAt(double t_s, double duration_s) const {
  return std::clamp(t_s - LidarOffsetAt(t_s), 0.0, duration_s);
}

}  // namespace roamer::sim
