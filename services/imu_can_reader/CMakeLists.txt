# roamer_imu_can_reader: Xsens MTi over SocketCAN (or a candump log) → roamer/imu at 400 Hz.
roamer_executable(roamer_imu_can_reader
  SOURCES main.cpp node.cpp converter.cpp
  LIBS roamer_service roamer_can roamer_config_can)
