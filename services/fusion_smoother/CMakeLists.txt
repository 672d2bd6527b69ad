# The node's parameter table and loader (no DDS): the service and roamer_config_doc use it.
add_library(roamer_fusion_node_params STATIC fusion_node_params.cpp)
target_include_directories(roamer_fusion_node_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(roamer_fusion_node_params PRIVATE ${ROAMER_WARNINGS})
target_link_libraries(roamer_fusion_node_params PUBLIC roamer_config_core)
roamer_executable(roamer_fusion_smoother
  SOURCES main.cpp node.cpp converter.cpp
  LIBS roamer_service roamer_msg_convert roamer_estimation roamer_config_estimation roamer_formats roamer_fusion_node_params)
