# LiDAR odometry bridge core. Two targets so the pure part stays free of files and sockets:
#   roamer_lidar     the chain (poses → IMU-frame relative motion), the datagram codec, Params;
#   roamer_lidar_io  the pose sources behind one interface (TUM file replay, UDP).
roamer_library(roamer_lidar
  SOURCES src/chain.cpp src/datagram.cpp src/source_params.cpp src/ros2_odometry.cpp
  PUBLIC_LIBS roamer_core)
roamer_library(roamer_lidar_io
  SOURCES src/tum_file_source.cpp src/udp_source.cpp
  PUBLIC_LIBS roamer_lidar roamer_formats)
