roamer_test(test_mcap SOURCES test_mcap_layout.cpp test_mcap_roundtrip.cpp test_mcap_corrupt.cpp
  test_idl_resolve.cpp LIBS roamer_mcap LABELS unit)
# The recorder's topic table and CDR codec (Fast DDS types, no participant).
roamer_test(test_record_topics SOURCES test_cdr_codec.cpp LIBS roamer_record_topics LABELS unit)

# Cross-check with Foxglove's MCAP/omgidl libraries (npm; skipped when not installed).
roamer_executable(mcap_fixture SOURCES mcap_fixture.cpp LIBS roamer_record_topics nlohmann_json::nlohmann_json NO_INSTALL)
set(ROAMER_MCAP_JS_DIR ${CMAKE_BINARY_DIR}/mcap_js CACHE PATH
    "Where mcap_js_deps installs the npm packages of tests/mcap/js")
add_custom_target(mcap_js_deps
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ROAMER_MCAP_JS_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/js/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/js/package-lock.json ${ROAMER_MCAP_JS_DIR}
  COMMAND npm ci --no-audit --no-fund --prefix ${ROAMER_MCAP_JS_DIR}
  COMMENT "npm: @mcap/core and @foxglove/omgidl-* for the MCAP cross-check"
  VERBATIM)
add_test(NAME mcap_foxglove_crosscheck
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_crosscheck.sh $<TARGET_FILE:mcap_fixture>
          $<TARGET_FILE:roamer_mcap_tool> ${ROAMER_MCAP_JS_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/js/check_mcap.js ${CMAKE_CURRENT_BINARY_DIR}/crosscheck)
set_tests_properties(mcap_foxglove_crosscheck PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 60)

# roamer_record + roamer_mcap replay as processes on a private domain.
roamer_test(test_record_replay SOURCES test_record_replay.cpp LIBS roamer_mcap roamer_test_support
  LABELS integration TIMEOUT 120)
add_dependencies(test_record_replay roamer_record roamer_mcap_tool mcap_fixture)

roamer_benchmark(bench_mcap SOURCES bench_mcap.cpp LIBS roamer_mcap)
