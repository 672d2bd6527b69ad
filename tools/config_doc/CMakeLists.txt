# roamer_config_doc: the configuration reference (README "Configuration reference") generated from
# the parameter tables, so the README cannot drift from the code; test_config_reference checks it.
roamer_executable(roamer_config_doc SOURCES main.cpp LIBS roamer_config_estimation roamer_config_lidar roamer_config_radar roamer_config_can
  roamer_config_sim roamer_fusion_node_params roamer_supervisor_params roamer_ros2_mirror_params roamer_cli NO_INSTALL)
add_test(NAME test_config_reference
         COMMAND roamer_config_doc --check ${CMAKE_SOURCE_DIR}/README.md)
set_tests_properties(test_config_reference PROPERTIES LABELS unit TIMEOUT 30)
