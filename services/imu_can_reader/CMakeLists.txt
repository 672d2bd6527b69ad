roamer_executable(roamer_imu_can_reader
  SOURCES main.cpp node.cpp
  LIBS roamer_service)
