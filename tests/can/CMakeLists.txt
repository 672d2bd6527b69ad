# CAN core (roamer_can) and its YAML loader: unit tests, no DDS.
roamer_test(test_can
  SOURCES test_candump.cpp test_xsens_codec.cpp test_xsens_assembler.cpp test_sensor_clock.cpp
          test_xsens_imu_pipeline.cpp test_frame_sources.cpp test_imu_can_yaml.cpp
  LIBS roamer_can roamer_config_can
  LABELS unit)

# The real roamer_imu_can_reader process replaying the simulated default drive's CAN log on a
# private DDS domain; the subscriber compares every sample with the regenerated simulator output.
roamer_test(test_imu_can_reader_integration
  SOURCES integration_imu_can_reader.cpp
  LIBS roamer_transport roamer_dataset_writer roamer_config_sim roamer_test_support
  LABELS integration TIMEOUT 120)
add_dependencies(test_imu_can_reader_integration roamer_imu_can_reader)
set_tests_properties(test_imu_can_reader_integration PROPERTIES FIXTURES_REQUIRED dataset_default_s1)
