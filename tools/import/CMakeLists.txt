# roamer_import: a ROS 1 bag or ROS 2 MCAP bag → a dataset folder (origin: import).
roamer_library(roamer_importer SOURCES import_map.cpp importer.cpp
  PUBLIC_LIBS roamer_bag roamer_can roamer_dataset roamer_config_core roamer_formats
  PRIVATE_LIBS yaml-cpp)
target_include_directories(roamer_importer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
roamer_executable(roamer_import SOURCES main.cpp LIBS roamer_importer)
target_compile_definitions(roamer_import PRIVATE ROAMER_DEFAULT_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
