#include "roamer/config/vehicle_yaml.h"

namespace roamer::config {

VehicleParams LoadVehicle(const ParamReader& r) {
  VehicleParams v;
  r.Get("extrinsics.T_imu_radar", &v.T_imu_radar);
  r.Get("extrinsics.T_imu_lidar", &v.T_imu_lidar);
  r.Get("gravity_mps2", &v.gravity_mps2);
  const ParamReader imu = r.Child("imu");
  imu.Get("rate_hz", &v.imu.rate_hz);
  imu.Get("gyro_noise_density_radps_rthz", &v.imu.gyro_noise_density);
  imu.Get("accel_noise_density_mps2_rthz", &v.imu.accel_noise_density);
  imu.Get("gyro_bias_stability_radps", &v.imu.gyro_bias_stability);
  imu.Get("accel_bias_stability_mps2", &v.imu.accel_bias_stability);
  imu.Get("gyro_random_walk_radps2_rthz", &v.imu.gyro_random_walk);
  imu.Get("accel_random_walk_mps3_rthz", &v.imu.accel_random_walk);
  imu.Get("accel_lsb_mps2", &v.imu.accel_lsb_mps2);
  imu.Get("gyro_lsb_radps", &v.imu.gyro_lsb_radps);
  imu.GetOr("gyro_range_radps", &v.imu.gyro_range_radps);
  imu.GetOr("accel_range_mps2", &v.imu.accel_range_mps2);
  const ParamReader wf = r.Child("radar.waveform");
  wf.Get("n_range", &v.radar_waveform.n_range);
  wf.Get("n_doppler", &v.radar_waveform.n_doppler);
  wf.Get("range_res_m", &v.radar_waveform.range_res_m);
  wf.Get("doppler_res_mps", &v.radar_waveform.doppler_res_mps);
  wf.Get("pixel_rows", &v.radar_waveform.pixel_rows);
  wf.Get("pixel_cols", &v.radar_waveform.pixel_cols);
  wf.GetDegrees("pixel_width_deg", &v.radar_waveform.pixel_width_rad);
  wf.GetDegrees("pixel_height_deg", &v.radar_waveform.pixel_height_rad);
  const ParamReader sw = r.Child("radar.sweep");
  sw.GetDegrees("az_min_deg", &v.radar_sweep.az_min_rad);
  sw.GetDegrees("az_max_deg", &v.radar_sweep.az_max_rad);
  sw.GetDegrees("az_step_deg", &v.radar_sweep.az_step_rad);
  sw.GetDegrees("elevation_deg", &v.radar_sweep.elevation_rad);
  sw.Get("beam_period_s", &v.radar_sweep.beam_period_s);
  sw.Get("boustrophedon", &v.radar_sweep.boustrophedon);
  r.Get("lidar.rate_hz", &v.lidar_rate_hz);
  if (auto s = v.Validate(); !s) throw ConfigError(r.origin() + ": " + s.reason);
  return v;
}

VehicleParams LoadVehicleFile(const std::string& path) {
  const ParamReader r = ParamReader::FromFile(path);
  VehicleParams v = LoadVehicle(r);
  r.Finish();
  return v;
}

}  // namespace roamer::config
