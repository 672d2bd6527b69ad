# roamer_radar_driver: range-Doppler beams → CA-CFAR → consensus radial speed (roamer/radar_velocity).
# roamer_radar_sources: the beam sources (simulation, beam file, TCP), a library so tests and the
# render tool can use them without DDS.
roamer_library(roamer_radar_sources
  SOURCES beam_source.cpp
  PUBLIC_LIBS roamer_radar roamer_formats
  PRIVATE_LIBS roamer_sim roamer_dataset roamer_dataset_writer roamer_config_sim)
target_include_directories(roamer_radar_sources PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
roamer_executable(roamer_radar_driver
  SOURCES main.cpp node.cpp converter.cpp
  LIBS roamer_service roamer_radar_sources roamer_config_radar)
