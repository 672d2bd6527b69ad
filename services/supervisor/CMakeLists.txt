roamer_executable(roamer_supervisor
  SOURCES main.cpp node.cpp
  LIBS roamer_service roamer_supervision)
