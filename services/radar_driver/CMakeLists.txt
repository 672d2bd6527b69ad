roamer_executable(roamer_radar_driver
  SOURCES main.cpp node.cpp
  LIBS roamer_service)
