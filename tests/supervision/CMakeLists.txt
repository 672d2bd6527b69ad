roamer_test(test_supervision SOURCES test_sensor_monitor.cpp test_lidar_consistency.cpp test_stamp_skew.cpp
  LIBS roamer_supervision LABELS unit)
