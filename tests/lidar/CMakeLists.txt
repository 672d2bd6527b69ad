# LiDAR odometry bridge: chain (extrinsics, resets, withholding), datagram codec, pose sources
# (file replay with an injected clock, UDP on loopback), and the YAML loader. No DDS.
roamer_test(test_lidar
  SOURCES test_lidar_chain.cpp test_lidar_datagram.cpp test_lidar_sources.cpp test_lidar_yaml.cpp
  LIBS roamer_lidar_io roamer_config
  LABELS unit)

