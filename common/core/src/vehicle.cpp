#include "roamer/core/vehicle.h"

#include <cmath>

namespace roamer {

Status ImuNoiseSpec::Validate() const {
  if (!(rate_hz > 0.0 && rate_hz <= 10000.0)) return Status::Error("imu.rate_hz must be in (0, 10000]");
  for (double v : {gyro_noise_density, accel_noise_density, gyro_bias_stability,
                   accel_bias_stability, gyro_random_walk, accel_random_walk}) {
    if (!(v >= 0.0) || !std::isfinite(v)) return Status::Error("imu noise terms must be finite and >= 0");
  }
  if (!(accel_lsb_mps2 > 0.0) || !(gyro_lsb_radps > 0.0))
    return Status::Error("imu quantisation steps must be > 0");
  if (!(gyro_range_radps > 0.0 && gyro_range_radps <= 100.0))
    return Status::Error("imu.gyro_range_radps must be in (0, 100]");
  if (!(accel_range_mps2 > 0.0 && accel_range_mps2 <= 2000.0))
    return Status::Error("imu.accel_range_mps2 must be in (0, 2000]");
  return Status::Ok();
}

Status VehicleParams::Validate() const {
  if (!(gravity_mps2 > 9.7 && gravity_mps2 < 9.9)) return Status::Error("gravity_mps2 outside 9.7..9.9");
  if (!(lidar_rate_hz > 0.0 && lidar_rate_hz <= 1000.0)) return Status::Error("lidar_rate_hz must be in (0, 1000]");
  for (const Pose3* T : {&T_imu_radar, &T_imu_lidar}) {
    if (!T->p.allFinite() || !T->R.allFinite()) return Status::Error("extrinsics must be finite");
    if ((T->R.transpose() * T->R - Mat3::Identity()).norm() > 1e-6 || T->R.determinant() < 0.0)
      return Status::Error("extrinsic rotations must be rotations");
  }
  if (auto s = imu.Validate(); !s) return s;
  if (auto s = radar_waveform.Validate(); !s) return Status::Error("radar.waveform: " + s.reason);
  if (auto s = radar_sweep.Validate(); !s) return Status::Error("radar.sweep: " + s.reason);
  return Status::Ok();
}

}  // namespace roamer
