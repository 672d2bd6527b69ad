# Bag import: bad input against the importer library, and the full round trip (simulated drive →
# ROS 1 bag / ROS 2 MCAP → roamer_import → roamer_offline RI and LRI) against the native dataset.
roamer_test(test_import SOURCES test_import.cpp LIBS roamer_importer roamer_bag roamer_can LABELS unit)
add_test(NAME bag_roundtrip_equality
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bag_roundtrip.py ${CMAKE_CURRENT_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/roundtrip_work)
set_tests_properties(bag_roundtrip_equality PROPERTIES LABELS accuracy TIMEOUT 600)
# The script finds the tools in one folder.
add_custom_target(bag_roundtrip_tools ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/bin
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:roamer_sim_tool> ${CMAKE_CURRENT_BINARY_DIR}/bin/roamer_sim
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:roamer_bag_export> ${CMAKE_CURRENT_BINARY_DIR}/bin/roamer_bag_export
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:roamer_import> ${CMAKE_CURRENT_BINARY_DIR}/bin/roamer_import
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:roamer_offline> ${CMAKE_CURRENT_BINARY_DIR}/bin/roamer_offline
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:roamer_eval_tool> ${CMAKE_CURRENT_BINARY_DIR}/bin/roamer_eval
  DEPENDS roamer_sim_tool roamer_bag_export roamer_import roamer_offline roamer_eval_tool)
# ROS's own ROS 1 bag library reads our bags, and bags it writes (bz2, roslz4) import identically
# (skipped when Debian python3-rosbag is missing).
add_test(NAME rosbag_crosscheck
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/rosbag_crosscheck.py ${CMAKE_CURRENT_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/rosbag_work)
set_tests_properties(rosbag_crosscheck PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 300)
# The imported short drive replayed through the five services on a private DDS domain (the
# importer's imu.candump, the LiDAR pose file, the point-cloud scans): State against the truth,
# no sample lost by any service. Serial: a real-time replay.
add_test(NAME import_service_replay
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/service_replay.py ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/service_replay_work)
set_tests_properties(import_service_replay PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE)
