roamer_executable(roamer_fusion_smoother
  SOURCES main.cpp node.cpp converter.cpp
  LIBS roamer_service roamer_msg_convert roamer_estimation roamer_config_estimation roamer_formats)
