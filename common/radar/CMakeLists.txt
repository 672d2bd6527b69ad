# Radar DSP core (ROAMER paper, "Radar Signal Processing"): CA-CFAR, trimming, per-pixel column
# choice, consensus, beam validation. Pure C++: no DDS, no files, no sockets.
roamer_library(roamer_radar
  SOURCES src/cfar.cpp src/beam_processor.cpp src/beam_validator.cpp src/params.cpp src/synthetic_beam.cpp src/source_params.cpp
          src/pointcloud_ego_velocity.cpp
  PUBLIC_LIBS roamer_core)
target_compile_options(roamer_radar PRIVATE -O3)
