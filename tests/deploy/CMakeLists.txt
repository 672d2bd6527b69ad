# `cmake --install` into a temporary prefix yields binaries, units, configs and profiles; the
# units pass `systemd-analyze verify`.
add_test(NAME test_install_and_units
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR})
set_tests_properties(test_install_and_units PROPERTIES LABELS integration TIMEOUT 120)
# Least privilege: every installed unit rated by `systemd-analyze security --offline=true`, each
# exposure recorded in build/deploy/unit_security.json, goal <= 2.0.
add_test(NAME test_unit_security
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_unit_security.sh ${CMAKE_BINARY_DIR} 2.0)
set_tests_properties(test_unit_security PROPERTIES LABELS integration TIMEOUT 120)
