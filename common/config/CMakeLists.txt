# YAML → Params loaders. Core libraries never parse files; this library (service/tool layer) does.
# Each area adds src/<area>_yaml.cpp and include/roamer/config/<area>_yaml.h.
file(GLOB ROAMER_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
roamer_library(roamer_config
  SOURCES ${ROAMER_CONFIG_SOURCES}
  PUBLIC_LIBS roamer_core yaml-cpp)
file(GLOB ROAMER_CONFIG_EXTRA_LIBS_FILE ${CMAKE_CURRENT_SOURCE_DIR}/libs.cmake)
# libs.cmake lists the core libraries whose Params these loaders fill (kept beside the sources).
include(${CMAKE_CURRENT_SOURCE_DIR}/libs.cmake OPTIONAL)
