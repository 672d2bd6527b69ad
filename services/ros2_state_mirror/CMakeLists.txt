# roamer_ros2_state_mirror: roamer/state → ROS 2 rt/roamer/odometry (nav_msgs/Odometry) and rt/tf.
roamer_executable(roamer_ros2_state_mirror
  SOURCES main.cpp node.cpp converter.cpp params.cpp
  LIBS roamer_service roamer_config_core)
