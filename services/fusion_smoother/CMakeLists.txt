roamer_executable(roamer_fusion_smoother
  SOURCES main.cpp node.cpp
  LIBS roamer_service)
