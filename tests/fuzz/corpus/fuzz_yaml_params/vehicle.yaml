# The vehicle: extrinsics and sensor specifications. Read by the simulator (as truth) and by every
# service (as calibration), so the two always agree. Frames: IMU x forward, y left, z up.
gravity_mps2: 9.80665          # local gravity magnitude the simulator applies [m/s²]

extrinsics:
  T_imu_radar:                 # radar frame in the IMU frame (roof front, pitched down 2°)
    translation_m: [1.20, 0.05, 0.35]
    rotation_rpy_deg: [0.0, 2.0, 0.0]
  T_imu_lidar:                 # LiDAR frame in the IMU frame (roof, yawed 90°)
    translation_m: [0.40, 0.00, 0.90]
    rotation_rpy_deg: [0.0, 0.0, 90.0]

imu:                           # Xsens MTi-630 (datasheet values)
  rate_hz: 400.0
  gyro_noise_density_radps_rthz: 1.2217e-4    # 0.007 °/s/√Hz
  accel_noise_density_mps2_rthz: 5.886e-4     # 60 µg/√Hz
  gyro_bias_stability_radps: 3.878e-5         # 8 °/h in-run
  accel_bias_stability_mps2: 1.2e-4           # ~12 µg in-run
  gyro_random_walk_radps2_rthz: 2.0e-6
  accel_random_walk_mps3_rthz: 2.0e-5
  accel_lsb_mps2: 0.00390625                  # 2^-8 m/s² (CAN Acceleration)
  gyro_lsb_radps: 0.001953125                 # 2^-9 rad/s (CAN RateOfTurn)

radar:                         # Echodyne EchoDrive, S21a chirp (ROAMER paper, Table 1)
  waveform:
    n_range: 256
    n_doppler: 512
    range_res_m: 0.49
    doppler_res_mps: 0.169
    pixel_rows: 3
    pixel_cols: 4
    pixel_width_deg: 1.0
    pixel_height_deg: 2.5
  sweep:
    az_min_deg: -40.0
    az_max_deg: 40.0
    az_step_deg: 4.0
    elevation_deg: -2.5
    beam_period_s: 0.0158
    boustrophedon: true

lidar:
  rate_hz: 10.0
