# A ROS 1 bag with a TI mmWave radar (ti_mmwave_rospkg: PointCloud2 with x y z intensity velocity)
# and an IMU whose driver publishes FRD axes in deg/s. Topic names and extrinsics are placeholders:
# adapt them to the recording (roamer_import lists the bag's topics when one is missing).
imu:
  topic: /imu/data
  gyro_unit: deg/s
  accel_unit: m/s^2
  axes: frd
  stamp: header
radar:
  topic: /ti_mmwave/radar_scan_pcl
  kind: pointcloud
  fields: {x: x, y: y, z: z, doppler: velocity, snr: intensity}
  doppler_sign: 1
  T_imu_radar:
    translation_m: [0.10, 0.00, 0.05]
    rotation_rpy_deg: [0.0, 0.0, 0.0]
  time_offset_s: 0.0
