roamer_library(roamer_core
  SOURCES src/lie.cpp src/vehicle.cpp src/radar_geometry.cpp src/ros_conventions.cpp
  PUBLIC_LIBS Eigen3::Eigen)
