# roamer_lidar_bridge: external LiDAR odometry poses → roamer/lidar_odometry (IMU frame).
roamer_executable(roamer_lidar_bridge
  SOURCES main.cpp node.cpp converter.cpp ros2_odometry_source.cpp
  LIBS roamer_service roamer_lidar_io roamer_config_lidar)
