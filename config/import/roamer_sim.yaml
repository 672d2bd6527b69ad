# roamer_import mapping for bags written by roamer_bag_export (a simulated drive): the topics,
# fields and extrinsics of config/vehicle.yaml. Keys: config/import/README.md.
imu:
  topic: /imu                 # sensor_msgs/Imu
  gyro_unit: rad/s            # rad/s | deg/s
  accel_unit: m/s^2           # m/s^2 | g
  axes: flu                   # flu (x forward, y left, z up) | frd (x forward, y right, z down)
  stamp: header               # header | log (the recorder's receive time)
  time_offset_s: 0.0          # added to every IMU stamp [s]
lidar_odometry:
  topic: /lidar/odometry      # nav_msgs/Odometry or geometry_msgs/PoseStamped
  T_imu_lidar:                # the pose's child frame (here the LiDAR) in the IMU frame
    translation_m: [0.40, 0.00, 0.90]
    rotation_rpy_deg: [0.0, 0.0, 90.0]
  time_offset_s: 0.0
radar:
  topic: /radar/points        # sensor_msgs/PointCloud2
  kind: pointcloud
  fields: {x: x, y: y, z: z, doppler: velocity, snr: intensity}
  doppler_sign: 1             # 1: the field is the range rate (negative when closing); -1: closing speed
  T_imu_radar:
    translation_m: [1.20, 0.05, 0.35]
    rotation_rpy_deg: [0.0, 2.0, 0.0]
  time_offset_s: 0.0
ground_truth:
  topic: /ground_truth/pose         # geometry_msgs/PoseStamped or nav_msgs/Odometry: T_world_imu
  twist_topic: /ground_truth/twist  # optional geometry_msgs/TwistStamped in the IMU frame
  time_offset_s: 0.0
