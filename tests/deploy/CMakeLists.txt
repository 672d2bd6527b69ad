# `cmake --install` into a temporary prefix yields binaries, units, configs and profiles; the
# units pass `systemd-analyze verify`.
add_test(NAME test_install_and_units
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR})
set_tests_properties(test_install_and_units PROPERTIES LABELS integration TIMEOUT 120)
