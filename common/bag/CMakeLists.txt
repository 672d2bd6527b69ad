# roamer_bag: ROS 1 bags (v2.0) and ROS 2 MCAP bags, read and written without ROS: message
# definitions parsed from the file, a generic ROS 1 / CDR (de)serialiser driven by them, and
# conversions of the standard sensor types to SI structs. No DDS.
roamer_library(roamer_bag
  SOURCES src/msg_definition.cpp src/msg_codec.cpp src/ros1_bag.cpp src/ros_types.cpp src/bag_file.cpp
  PUBLIC_LIBS roamer_core roamer_compression
  PRIVATE_LIBS roamer_mcap)
