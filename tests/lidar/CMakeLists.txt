# LiDAR odometry bridge: chain (extrinsics, resets, withholding), datagram codec, pose sources
# (file replay with an injected clock, UDP on loopback), and the YAML loader. No DDS.
roamer_test(test_lidar
  SOURCES test_lidar_chain.cpp test_lidar_datagram.cpp test_lidar_sources.cpp test_lidar_yaml.cpp
  LIBS roamer_lidar_io roamer_config_lidar
  LABELS unit)

# The real service process on a private DDS domain, replaying the simulated default drive; the
# subscriber compares every relative factor with the truth.
roamer_test(test_lidar_bridge_integration
  SOURCES test_lidar_bridge_integration.cpp
  LIBS roamer_service roamer_msg_convert roamer_lidar roamer_eval roamer_config_lidar roamer_test_support
  LABELS integration TIMEOUT 120)
add_dependencies(test_lidar_bridge_integration roamer_lidar_bridge)
set_tests_properties(test_lidar_bridge_integration PROPERTIES FIXTURES_REQUIRED dataset_default_s1)
