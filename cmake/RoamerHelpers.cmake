# Helpers shared by every CMakeLists.txt of the project.

set(ROAMER_WARNINGS -Wall -Wextra -Wno-unused-parameter)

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

# roamer_library(NAME SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# A core library: headers under include/, warnings on.
function(roamer_library NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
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
endfunction()

# roamer_executable(NAME SOURCES ... [LIBS ...] [NO_INSTALL])
function(roamer_executable NAME)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_compile_options(${NAME} PRIVATE ${ROAMER_WARNINGS})
  target_link_libraries(${NAME} PRIVATE ${ARG_LIBS})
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
  target_compile_definitions(${NAME} PRIVATE
    ROAMER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ROAMER_BINARY_DIR="${CMAKE_BINARY_DIR}"
    ROAMER_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config"
    ROAMER_DEPLOY_DIR="${CMAKE_SOURCE_DIR}/deploy")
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
