# The supervisor's parameter table and loader (no DDS): the service and roamer_config_doc use it.
add_library(roamer_supervisor_params STATIC supervisor_params.cpp)
target_include_directories(roamer_supervisor_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(roamer_supervisor_params PRIVATE ${ROAMER_WARNINGS})
target_link_libraries(roamer_supervisor_params PUBLIC roamer_supervision roamer_config_core)
roamer_executable(roamer_supervisor
  SOURCES main.cpp node.cpp
  LIBS roamer_service roamer_supervision roamer_supervisor_params)
