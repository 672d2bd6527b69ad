#include "roamer/core/vehicle.h"

#include <cmath>

namespace roamer {

Status ImuNoiseSpec::Validate() const {
  if (!(rate_hz > 0.0)) return Status::Error("imu.rate_hz must be > 0");
  for (double v : {gyro_noise_density, accel_noise_density, gyro_bias_stability,
                   accel_bias_stability, gyro_random_walk, accel_random_walk}) {
    if (!(v >= 0.0) || !std::isfinite(v)) return Status::Error("imu noise terms must be finite and >= 0");
  }
  if (!(accel_lsb_mps2 > 0.0) || !(gyro_lsb_radps > 0.0))
    return Status::Error("imu quantisation steps must be > 0");
  return Status::Ok();
}

Status VehicleParams::Validate() const {
  if (!(gravity_mps2 > 9.7 && gravity_mps2 < 9.9)) return Status::Error("gravity_mps2 outside 9.7..9.9");
  if (!(lidar_rate_hz > 0.0)) return Status::Error("lidar_rate_hz must be > 0");
  if (auto s = imu.Validate(); !s) return s;
  if (auto s = radar_waveform.Validate(); !s) return Status::Error("radar.waveform: " + s.reason);
  if (auto s = radar_sweep.Validate(); !s) return Status::Error("radar.sweep: " + s.reason);
  return Status::Ok();
}

}  // namespace roamer
