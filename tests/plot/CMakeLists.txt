# tools/plot/roamer_plots.py on synthetic demo folders (Debian's /usr/bin/python3 + matplotlib).
add_test(NAME test_plots
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.py
          --script ${CMAKE_SOURCE_DIR}/tools/plot/roamer_plots.py --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(test_plots PROPERTIES LABELS unit TIMEOUT 180 SKIP_RETURN_CODE 77)
