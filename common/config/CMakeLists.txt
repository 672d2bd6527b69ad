# YAML → Params loaders. Core libraries never parse files; these libraries (service/tool layer) do.
# roamer_config_core: the strict reader and the vehicle file (all the service skeleton needs).
roamer_library(roamer_config_core
  SOURCES src/param_reader.cpp src/vehicle_yaml.cpp
  PUBLIC_LIBS roamer_core yaml-cpp)
# roamer_config: every area's loader (src/<area>_yaml.cpp + include/roamer/config/<area>_yaml.h);
# libs.cmake links the core libraries whose Params they fill.
file(GLOB ROAMER_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*_yaml.cpp)
list(REMOVE_ITEM ROAMER_CONFIG_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/vehicle_yaml.cpp)
# The service files' `service.realtime` block is validated by its owner, roamer_realtime (no DDS).
roamer_library(roamer_config
  SOURCES ${ROAMER_CONFIG_SOURCES}
  PUBLIC_LIBS roamer_config_core roamer_realtime)
include(${CMAKE_CURRENT_SOURCE_DIR}/libs.cmake OPTIONAL)
