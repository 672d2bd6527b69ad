#pragma once
// The vehicle: sensor extrinsics and sensor specifications, read by the simulator and by every
// service from one file (config/vehicle.yaml), so the two can never disagree.
#include <cmath>
#include <string>

#include "roamer/core/lie.h"
#include "roamer/core/radar_geometry.h"
#include "roamer/core/status.h"

namespace roamer {

/// IMU noise as a continuous-time spec (the Xsens MTi-630 datasheet by default).
struct ImuNoiseSpec {
  double rate_hz = 400.0;                   ///< output rate
  double gyro_noise_density = 1.2217e-4;    ///< [rad/s/√Hz]  (0.007 °/s/√Hz)
  double accel_noise_density = 5.886e-4;    ///< [m/s²/√Hz]   (60 µg/√Hz)
  double gyro_bias_stability = 3.878e-5;    ///< in-run bias stability [rad/s] (8 °/h)
  double accel_bias_stability = 1.2e-4;     ///< in-run bias stability [m/s²] (~12 µg)
  double gyro_random_walk = 2.0e-6;         ///< bias random walk [rad/s²/√Hz]
  double accel_random_walk = 2.0e-5;        ///< bias random walk [m/s³/√Hz]
  double accel_lsb_mps2 = 1.0 / 256.0;      ///< CAN quantisation of acceleration [m/s²]
  double gyro_lsb_radps = 1.0 / 512.0;      ///< CAN quantisation of rate of turn [rad/s]
  double gyro_range_radps = 2000.0 * M_PI / 180.0;  ///< measurement range, each axis [rad/s] (±2000 °/s)
  double accel_range_mps2 = 10.0 * 9.80665;         ///< measurement range, each axis [m/s²] (±10 g)
  Status Validate() const;
};

struct VehicleParams {
  Pose3 T_imu_radar;   ///< radar frame in the IMU frame
  Pose3 T_imu_lidar;   ///< LiDAR frame in the IMU frame
  double gravity_mps2 = 9.80665;  ///< local gravity magnitude used by the simulator truth
  ImuNoiseSpec imu;
  RadarWaveform radar_waveform;
  RadarSweep radar_sweep;
  double lidar_rate_hz = 10.0;
  Status Validate() const;
};

}  // namespace roamer
