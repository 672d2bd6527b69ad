# A ROS 2 MCAP bag in the RIO datasets' convention (radar PointCloud2 fields x y z v_doppler_mps
# snr_db), a LiDAR-inertial odometry that reports the IMU's pose, and ground-truth poses. Topic
# names and extrinsics are placeholders: adapt them to the recording.
imu:
  topic: /sensor_platform/imu
  gyro_unit: rad/s
  accel_unit: m/s^2
  axes: flu
lidar_odometry:
  topic: /lio/odometry          # nav_msgs/Odometry whose child frame is the IMU
  T_imu_lidar:
    translation_m: [0.0, 0.0, 0.0]
    rotation_rpy_deg: [0.0, 0.0, 0.0]
radar:
  topic: /sensor_platform/radar/scan
  kind: pointcloud
  fields: {x: x, y: y, z: z, doppler: v_doppler_mps, snr: snr_db}
  doppler_sign: 1
  T_imu_radar:
    translation_m: [0.05, 0.0, -0.03]
    rotation_rpy_deg: [0.0, 0.0, 0.0]
ground_truth:
  topic: /ground_truth/pose     # geometry_msgs/PoseStamped of the IMU in the world
