# roamer_ros2_state_mirror: roamer/state → ROS 2 rt/roamer/odometry (nav_msgs/Odometry) and rt/tf.
# The mirror's parameter table (no DDS): the service and roamer_config_doc use it.
add_library(roamer_ros2_mirror_params STATIC ros2_mirror_params.cpp)
target_include_directories(roamer_ros2_mirror_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(roamer_ros2_mirror_params PRIVATE ${ROAMER_WARNINGS})
target_link_libraries(roamer_ros2_mirror_params PUBLIC roamer_config_core)
roamer_executable(roamer_ros2_state_mirror
  SOURCES main.cpp node.cpp converter.cpp params.cpp
  LIBS roamer_service roamer_config_core roamer_ros2_mirror_params)
