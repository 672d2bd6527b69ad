# Offline runner: the same cores as the services, on a dataset, without DDS.
roamer_library(roamer_offline_inputs
  SOURCES offline_inputs.cpp
  PUBLIC_LIBS roamer_estimation roamer_can roamer_lidar roamer_radar roamer_radar_sources roamer_dataset
              roamer_config_estimation roamer_config_can roamer_config_lidar roamer_config_radar
              roamer_formats)
roamer_executable(roamer_offline SOURCES offline_main.cpp offline_run.cpp LIBS roamer_offline_inputs roamer_cli)
target_compile_definitions(roamer_offline PRIVATE ROAMER_DEFAULT_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
roamer_executable(roamer_radar_offline SOURCES radar_offline_main.cpp LIBS roamer_offline_inputs roamer_cli Threads::Threads)
target_compile_definitions(roamer_radar_offline PRIVATE ROAMER_DEFAULT_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
roamer_executable(roamer_radar_eval SOURCES radar_eval_main.cpp LIBS roamer_offline_inputs roamer_cli)
target_compile_definitions(roamer_radar_eval PRIVATE ROAMER_DEFAULT_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
