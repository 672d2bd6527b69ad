#include "roamer/core/vehicle.h"

#include "roamer/core/vehicle_params.h"

#include <cmath>

namespace roamer {

const ParamTable<ImuNoiseSpec>& ImuNoiseSpecParamTable() {
  using P = ImuNoiseSpec;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, rate_hz, "rate_hz", "Hz", Range::OpenClosed(0, 10000), "output rate"),
      ROAMER_PARAM_REQUIRED(P, gyro_noise_density, "gyro_noise_density_radps_rthz", "rad/s/sqrt(Hz)", Range::Closed(0, 0.1), "white gyro noise (bound: 5.7 deg/s/sqrt(Hz), far above any IMU)"),
      ROAMER_PARAM_REQUIRED(P, accel_noise_density, "accel_noise_density_mps2_rthz", "m/s^2/sqrt(Hz)", Range::Closed(0, 1), "white accelerometer noise (bound: 0.1 g/sqrt(Hz))"),
      ROAMER_PARAM_REQUIRED(P, gyro_bias_stability, "gyro_bias_stability_radps", "rad/s", Range::Closed(0, 0.1), "in-run gyro bias stability (bound: 5.7 deg/s)"),
      ROAMER_PARAM_REQUIRED(P, accel_bias_stability, "accel_bias_stability_mps2", "m/s^2", Range::Closed(0, 1), "in-run accelerometer bias stability (bound: 0.1 g)"),
      ROAMER_PARAM_REQUIRED(P, gyro_random_walk, "gyro_random_walk_radps2_rthz", "rad/s^2/sqrt(Hz)", Range::Closed(0, 0.1), "gyro bias random walk (bound added)"),
      ROAMER_PARAM_REQUIRED(P, accel_random_walk, "accel_random_walk_mps3_rthz", "m/s^3/sqrt(Hz)", Range::Closed(0, 1), "accelerometer bias random walk (bound added)"),
      ROAMER_PARAM_REQUIRED(P, accel_lsb_mps2, "accel_lsb_mps2", "m/s^2", Range::OpenClosed(0, 1), "CAN quantisation of acceleration (2^-8)"),
      ROAMER_PARAM_REQUIRED(P, gyro_lsb_radps, "gyro_lsb_radps", "rad/s", Range::OpenClosed(0, 1), "CAN quantisation of rate of turn (2^-9)"),
      ROAMER_PARAM(P, gyro_range_radps, "gyro_range_radps", "rad/s", Range::OpenClosed(0, 100), "measurement range per axis (beyond: flagged clipped)"),
      ROAMER_PARAM(P, accel_range_mps2, "accel_range_mps2", "m/s^2", Range::OpenClosed(0, 2000), "measurement range per axis"),
  };
  return t;
}

const ParamTable<VehicleParams>& VehicleParamTable() {
  using P = VehicleParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM_REQUIRED(P, gravity_mps2, "gravity_mps2", "m/s^2", Range::Open(9.7, 9.9), "local gravity magnitude the simulator applies"),
    };
    AppendNested(&rows, ImuNoiseSpecParamTable(), "imu.", "imu.", [](P& p) -> ImuNoiseSpec& { return p.imu; });
    AppendNested(&rows, RadarWaveformParamTable(), "radar.waveform.", "radar_waveform.", [](P& p) -> RadarWaveform& { return p.radar_waveform; });
    AppendNested(&rows, RadarSweepParamTable(), "radar.sweep.", "radar_sweep.", [](P& p) -> RadarSweep& { return p.radar_sweep; });
    rows.push_back(ROAMER_PARAM_REQUIRED(P, lidar_rate_hz, "lidar.rate_hz", "Hz", Range::OpenClosed(0, 1000), "LiDAR odometry rate (the chain's nominal period is its inverse)"));
    return rows;
  }();
  return t;
}

Status ImuNoiseSpec::Validate() const {
  if (Status s = CheckRanges(ImuNoiseSpecParamTable(), *this); !s) return Status::Error("imu." + s.reason);
  return Status::Ok();
}

Status VehicleParams::Validate() const {
  if (Status s = CheckRanges(VehicleParamTable(), *this); !s) return s;
  for (const auto& [key, T] : {std::pair<const char*, const Pose3*>{"extrinsics.T_imu_radar", &T_imu_radar},
                               {"extrinsics.T_imu_lidar", &T_imu_lidar}}) {
    if (!T->p.allFinite() || !T->R.allFinite()) return Status::Error(std::string(key) + ": must be finite");
    if ((T->R.transpose() * T->R - Mat3::Identity()).norm() > 1e-6 || T->R.determinant() < 0.0)
      return Status::Error(std::string(key) + ": the rotation is not a rotation");
  }
  if (auto s = radar_waveform.Validate(); !s) return Status::Error("radar.waveform." + s.reason);
  if (auto s = radar_sweep.Validate(); !s) return Status::Error("radar.sweep." + s.reason);
  return Status::Ok();
}

}  // namespace roamer
