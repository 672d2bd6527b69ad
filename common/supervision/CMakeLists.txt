# Supervision core (no DDS): per-sensor state machines and the LiDAR consistency check.
roamer_library(roamer_supervision
  SOURCES src/sensor_monitor.cpp src/lidar_consistency.cpp src/stamp_skew.cpp src/params.cpp
  PUBLIC_LIBS roamer_core)
