# IDL → C++ with fastddsgen at build time, into the build tree (never committed).
# Consumers include "roamer_msgs/<Type>.h" and "roamer_msgs/<Type>PubSubTypes.h".
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(ROAMER_IDL_FILES Header Imu RadarVelocity LidarOdometry State Health EstimatorStatus)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen/roamer_msgs)
set(GEN_SOURCES "")
set(IDL_PATHS "")
foreach(name ${ROAMER_IDL_FILES})
  list(APPEND GEN_SOURCES ${GEN_DIR}/${name}.cxx ${GEN_DIR}/${name}PubSubTypes.cxx)
  list(APPEND IDL_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()
set(GEN_HEADERS "")
foreach(name ${ROAMER_IDL_FILES})
  list(APPEND GEN_HEADERS ${GEN_DIR}/${name}.h ${GEN_DIR}/${name}PubSubTypes.h)
endforeach()
# fastddsgen 2.3.0 needs the output folder to exist.
add_custom_command(
  OUTPUT ${GEN_SOURCES} ${GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${FASTDDSGEN} -d ${GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR} -replace ${IDL_PATHS}
  DEPENDS ${IDL_PATHS}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "fastddsgen: generating topic types"
  VERBATIM)
add_library(roamer_idl STATIC ${GEN_SOURCES})
target_include_directories(roamer_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(roamer_idl PUBLIC fastcdr fastrtps)
# Generated code is not ours to warn about.
target_compile_options(roamer_idl PRIVATE -w)
# The IDL sources are installed too: the MCAP recorder embeds them as omgidl schemas, and other
# DDS implementations can generate readers from them.
install(FILES ${IDL_PATHS} DESTINATION ${ROAMER_SHARE_INSTALL_DIR}/idl)

# ROS 2 message types (idl/ros2/, one file per ROS package) for talking to ROS 2 nodes on the
# wire; consumers include "ros2_msgs/<package>.h" and "ros2_msgs/<package>PubSubTypes.h".
set(ROS2_IDL_FILES builtin_interfaces std_msgs geometry_msgs nav_msgs sensor_msgs tf2_msgs)
set(ROS2_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen/ros2_msgs)
set(ROS2_GEN_FILES "")
set(ROS2_IDL_PATHS "")
foreach(name ${ROS2_IDL_FILES})
  list(APPEND ROS2_GEN_FILES ${ROS2_GEN_DIR}/${name}.cxx ${ROS2_GEN_DIR}/${name}PubSubTypes.cxx
                             ${ROS2_GEN_DIR}/${name}.h ${ROS2_GEN_DIR}/${name}PubSubTypes.h)
  list(APPEND ROS2_IDL_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/ros2/${name}.idl)
endforeach()
add_custom_command(
  OUTPUT ${ROS2_GEN_FILES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ROS2_GEN_DIR}
  COMMAND ${FASTDDSGEN} -d ${ROS2_GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR}/ros2 -replace ${ROS2_IDL_PATHS}
  DEPENDS ${ROS2_IDL_PATHS}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ros2
  COMMENT "fastddsgen: generating ROS 2 message types"
  VERBATIM)
list(FILTER ROS2_GEN_FILES INCLUDE REGEX "\\.cxx$")
add_library(roamer_ros2_idl STATIC ${ROS2_GEN_FILES})
target_include_directories(roamer_ros2_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(roamer_ros2_idl PUBLIC fastcdr fastrtps)
target_compile_options(roamer_ros2_idl PRIVATE -w)
install(FILES ${ROS2_IDL_PATHS} DESTINATION ${ROAMER_SHARE_INSTALL_DIR}/idl/ros2)
