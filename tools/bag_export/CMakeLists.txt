# roamer_bag_export: a dataset folder as a ROS 1 bag or a ROS 2 MCAP bag (tests, and users who want
# to look at a simulated drive in ROS tools).
roamer_library(roamer_bag_exporter SOURCES exporter.cpp PUBLIC_LIBS roamer_bag roamer_offline_inputs roamer_dataset)
target_include_directories(roamer_bag_exporter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tools/offline)
roamer_executable(roamer_bag_export SOURCES main.cpp LIBS roamer_bag_exporter)
target_compile_definitions(roamer_bag_export PRIVATE ROAMER_DEFAULT_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
