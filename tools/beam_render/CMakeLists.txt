# roamer_beam_render: one beam's 12 range-Doppler maps before/after CA-CFAR as a PNG.
roamer_executable(roamer_beam_render
  SOURCES main.cpp
  LIBS roamer_radar_sources roamer_radar roamer_formats roamer_config_radar opencv_core opencv_imgproc
       opencv_imgcodecs roamer_cli)
target_include_directories(roamer_beam_render PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(roamer_beam_render PRIVATE
  ROAMER_SOURCE_CONFIG_DIR="${ROAMER_SOURCE_CONFIG_DIR}")
