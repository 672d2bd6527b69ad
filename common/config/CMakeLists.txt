# YAML → Params loaders. Core libraries never parse files; these libraries (service/tool layer) do.
# Each area has its own small loader target that links only that area, so a tool needing one
# loader builds only what it loads (the scenario loader does not bring Ceres, the smoother's does
# not bring the simulator).
# roamer_config_core: the strict reader, the table loader (param_table_yaml.h) and the vehicle file.
roamer_library(roamer_config_core
  SOURCES src/param_reader.cpp src/vehicle_yaml.cpp
  PUBLIC_LIBS roamer_core yaml-cpp)
# The service files' `service.realtime` block is validated by its owner, roamer_realtime (no DDS).
roamer_library(roamer_config_estimation SOURCES src/estimation_yaml.cpp
  PUBLIC_LIBS roamer_config_core roamer_estimation)
roamer_library(roamer_config_lidar SOURCES src/lidar_yaml.cpp
  PUBLIC_LIBS roamer_config_core roamer_lidar roamer_realtime)
roamer_library(roamer_config_radar SOURCES src/radar_yaml.cpp
  PUBLIC_LIBS roamer_config_core roamer_radar roamer_realtime)
roamer_library(roamer_config_can SOURCES src/imu_can_yaml.cpp
  PUBLIC_LIBS roamer_config_core roamer_can roamer_realtime)
roamer_library(roamer_config_sim SOURCES src/radar_sim_yaml.cpp src/scenario_yaml.cpp src/calibration_error_yaml.cpp
  PUBLIC_LIBS roamer_config_core roamer_sim)
# Every area's loader at once: for the YAML fuzzer and tests that span areas, never for a service.
add_library(roamer_config INTERFACE)
target_link_libraries(roamer_config INTERFACE roamer_config_estimation roamer_config_lidar
  roamer_config_radar roamer_config_can roamer_config_sim)
