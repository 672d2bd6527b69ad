# Speaking ROS 2 on the wire. Unit tests of the conversions (no DDS), and the interoperability
# test against an independent DDS implementation: a Cyclone DDS peer whose C types Cyclone's own
# idlc generates at build time from the same idl/ files, talking to the real service processes.
roamer_test(test_ros2
  SOURCES test_ros2_conventions.cpp test_ros2_odometry.cpp test_ros2_imu.cpp test_ros2_yaml.cpp
          ${CMAKE_SOURCE_DIR}/services/ros2_state_mirror/params.cpp
  LIBS roamer_lidar roamer_can roamer_core roamer_config_can roamer_config_lidar roamer_transport roamer_ros2_mirror_params
  LABELS unit)
target_include_directories(test_ros2 PRIVATE ${CMAKE_SOURCE_DIR})

find_package(CycloneDDS CONFIG QUIET)
find_program(CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(STATUS "Cyclone DDS not found (Debian cyclonedds-dev, cyclonedds-tools): "
                 "test_ros2_cyclone_interop is skipped")
  return()
endif()

set(CY_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen/cyclone_types)
set(CY_SOURCES "")
foreach(spec ros2/builtin_interfaces ros2/std_msgs ros2/geometry_msgs ros2/nav_msgs ros2/sensor_msgs
             ros2/tf2_msgs Header Imu LidarOdometry State)
  get_filename_component(name ${spec} NAME)
  get_filename_component(dir ${CMAKE_SOURCE_DIR}/idl/${spec}.idl DIRECTORY)
  add_custom_command(
    OUTPUT ${CY_GEN_DIR}/${name}.c ${CY_GEN_DIR}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CY_GEN_DIR}
    COMMAND ${CYCLONE_IDLC} -o ${CY_GEN_DIR} -I ${dir} ${CMAKE_SOURCE_DIR}/idl/${spec}.idl
    DEPENDS ${CMAKE_SOURCE_DIR}/idl/${spec}.idl
    COMMENT "idlc (Cyclone DDS): ${spec}.idl"
    VERBATIM)
  list(APPEND CY_SOURCES ${CY_GEN_DIR}/${name}.c)
endforeach()
add_library(roamer_cyclone_types STATIC ${CY_SOURCES})
target_include_directories(roamer_cyclone_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(roamer_cyclone_types PUBLIC CycloneDDS::ddsc)
target_compile_options(roamer_cyclone_types PRIVATE -w)

# No Fast DDS in this binary: only Cyclone, the core libraries that read the dataset, and the
# child-process helper.
roamer_test(test_ros2_cyclone_interop
  SOURCES test_ros2_cyclone_interop.cpp
  LIBS roamer_cyclone_types roamer_can roamer_formats roamer_config_core roamer_core roamer_test_support
  LABELS integration TIMEOUT 180)
add_dependencies(test_ros2_cyclone_interop roamer_imu_can_reader roamer_lidar_bridge
                 roamer_fusion_smoother roamer_ros2_state_mirror)
set_tests_properties(test_ros2_cyclone_interop PROPERTIES FIXTURES_REQUIRED dataset_default_s1)
