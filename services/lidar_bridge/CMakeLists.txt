roamer_executable(roamer_lidar_bridge
  SOURCES main.cpp node.cpp
  LIBS roamer_service)
