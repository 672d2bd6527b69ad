# Helpers shared by every CMakeLists.txt of the project.

set(ROAMER_WARNINGS -Wall -Wextra -Wno-unused-parameter)

# Precompiled headers (ROAMER_PCH). Every TU parsed the standard library and Eigen (and gtest, or
# Ceres) again; one precompiled header per kind of target is parsed once and loaded by every TU
# of that kind (REUSE_FROM; measured: 10 % of the Release build's compile CPU, 23 % of the clang
# instrumented build's, 32 % of its test TUs'), each kind with its own compile
# flags (static libraries -fPIC, executables -fPIE: a PCH is only valid with the flags it was made
# with). The headers are force-included, so a TU that forgets one of them still compiles with
# the PCH on: -DROAMER_PCH=OFF builds without them and shows such a TU.
set(ROAMER_PCH_COMMON <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <cstdio> <cstring>
    <deque> <functional> <map> <memory> <mutex> <optional> <set> <sstream> <string> <thread>
    <unordered_map> <utility> <vector> <Eigen/Dense> <Eigen/Geometry>)
set(ROAMER_TEST_DEFINITIONS
  ROAMER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ROAMER_BINARY_DIR="${CMAKE_BINARY_DIR}"
  ROAMER_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config"
  ROAMER_DEPLOY_DIR="${CMAKE_SOURCE_DIR}/deploy")

# The three providers (one empty TU each); called once the packages are found.
function(roamer_pch_providers)
  if(NOT ROAMER_PCH)
    return()
  endif()
  set(src ${CMAKE_SOURCE_DIR}/cmake/pch_provider.cpp)
  set(main ${CMAKE_SOURCE_DIR}/cmake/pch_provider_main.cpp)
  add_library(roamer_pch_lib STATIC ${src})
  target_compile_options(roamer_pch_lib PRIVATE ${ROAMER_WARNINGS})
  target_link_libraries(roamer_pch_lib PRIVATE Eigen3::Eigen)
  target_precompile_headers(roamer_pch_lib PRIVATE ${ROAMER_PCH_COMMON})
  add_executable(roamer_pch_exe ${main})
  target_compile_options(roamer_pch_exe PRIVATE ${ROAMER_WARNINGS})
  target_link_libraries(roamer_pch_exe PRIVATE Eigen3::Eigen)
  target_precompile_headers(roamer_pch_exe PRIVATE ${ROAMER_PCH_COMMON})
  if(ROAMER_BUILD_TESTS)
    add_executable(roamer_pch_test ${main})
    target_compile_definitions(roamer_pch_test PRIVATE ${ROAMER_TEST_DEFINITIONS})
    target_compile_options(roamer_pch_test PRIVATE ${ROAMER_WARNINGS})
    target_link_libraries(roamer_pch_test PRIVATE Eigen3::Eigen GTest::gtest)
    target_precompile_headers(roamer_pch_test PRIVATE ${ROAMER_PCH_COMMON} <gtest/gtest.h>)
  endif()
endfunction()

# roamer_use_pch(TARGET lib|exe|test): TARGET's TUs load that kind's precompiled header.
function(roamer_use_pch TARGET KIND)
  if(NOT ROAMER_PCH)
    return()
  endif()
  target_precompile_headers(${TARGET} REUSE_FROM roamer_pch_${KIND})
  # The headers' own include dirs, for a TU that would fall back to parsing them.
  target_link_libraries(${TARGET} PRIVATE Eigen3::Eigen)
  if(KIND STREQUAL "test")
    target_link_libraries(${TARGET} PRIVATE GTest::gtest)
  endif()
endfunction()

# Adds every immediate subdirectory of DIR that has a CMakeLists.txt, in sorted order, so a new
# library, service, tool or test folder needs no edit of a shared list.
function(roamer_add_subdirectories DIR)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${DIR}/*)
  list(SORT children)
  foreach(child ${children})
    # ROAMER_ONLY_DIRS (developer aid, e.g. "common/core;common/config;tests/core"): when set,
    # only the listed folders are added; lets one area build while another is mid-edit.
    if(ROAMER_ONLY_DIRS AND NOT "${DIR}/${child}" IN_LIST ROAMER_ONLY_DIRS)
      continue()
    endif()
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${DIR}/${child})
    endif()
  endforeach()
endfunction()

# roamer_library(NAME SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...] [PCH_HEADERS ...])
# A core library: headers under include/, warnings on. PCH_HEADERS: the library's own precompiled
# header (the common one plus these) instead of the shared one.
function(roamer_library NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS;PCH_HEADERS" ${ARGN})
  if(NOT ARG_SOURCES)
    # A header-only library (or one whose first sources are still being written).
    add_library(${NAME} INTERFACE)
    target_include_directories(${NAME} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${NAME} INTERFACE ${ARG_PUBLIC_LIBS})
    return()
  endif()
  add_library(${NAME} STATIC ${ARG_SOURCES})
  target_include_directories(${NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(${NAME} PRIVATE ${ROAMER_WARNINGS})
  target_link_libraries(${NAME} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  if(ARG_PCH_HEADERS AND ROAMER_PCH)
    target_link_libraries(${NAME} PRIVATE Eigen3::Eigen)
    target_precompile_headers(${NAME} PRIVATE ${ROAMER_PCH_COMMON} ${ARG_PCH_HEADERS})
  else()
    roamer_use_pch(${NAME} lib)
  endif()
endfunction()

# roamer_executable(NAME SOURCES ... [LIBS ...] [NO_INSTALL])
function(roamer_executable NAME)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_compile_options(${NAME} PRIVATE ${ROAMER_WARNINGS})
  target_link_libraries(${NAME} PRIVATE ${ARG_LIBS})
  roamer_use_pch(${NAME} exe)
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${NAME} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# roamer_test(NAME SOURCES ... LIBS ... LABELS unit|integration|accuracy [TIMEOUT s] [RUN_SERIAL])
# One gtest executable registered as one CTest test (gtest_main), with labels for subsets:
#   ctest -L unit, ctest -L integration, ctest -L accuracy.
function(roamer_test NAME)
  cmake_parse_arguments(ARG "RUN_SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_compile_options(${NAME} PRIVATE ${ROAMER_WARNINGS})
  target_link_libraries(${NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${NAME} PRIVATE ${ROAMER_TEST_DEFINITIONS})
  roamer_use_pch(${NAME} test)
  add_test(NAME ${NAME} COMMAND ${NAME} --gtest_color=no)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set_tests_properties(${NAME} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  if(ARG_RUN_SERIAL)
    set_tests_properties(${NAME} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

# roamer_benchmark(NAME SOURCES ... LIBS ...): Google Benchmark executable, never a CTest test.
function(roamer_benchmark NAME)
  if(NOT ROAMER_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_compile_options(${NAME} PRIVATE ${ROAMER_WARNINGS})
  target_link_libraries(${NAME} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_compile_definitions(${NAME} PRIVATE ROAMER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ROAMER_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
endfunction()
