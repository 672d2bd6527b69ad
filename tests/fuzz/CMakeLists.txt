# libFuzzer targets (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DROAMER_BUILD_FUZZERS=ON
#   ./fuzz_candump_line -max_total_time=60 corpus_dir
# The fuzzed sources are compiled into each target with coverage and sanitizers (the normal
# roamer_can library stays uninstrumented, so the rest of the build is unaffected).
if(NOT ROAMER_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "ROAMER_BUILD_FUZZERS needs clang (CMAKE_CXX_COMPILER=clang++); fuzzers skipped")
  return()
endif()
set(ROAMER_CAN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../common/can)
set(ROAMER_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
function(roamer_fuzzer NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_include_directories(${NAME} PRIVATE ${ROAMER_CAN_DIR}/include)
  target_compile_options(${NAME} PRIVATE ${ROAMER_WARNINGS} ${ROAMER_FUZZ_FLAGS})
  target_link_options(${NAME} PRIVATE ${ROAMER_FUZZ_FLAGS})
  target_link_libraries(${NAME} PRIVATE roamer_core)
endfunction()
roamer_fuzzer(fuzz_candump_line SOURCES fuzz_candump_line.cpp
  ${ROAMER_CAN_DIR}/src/candump.cpp ${ROAMER_CAN_DIR}/src/can_frame.cpp)
roamer_fuzzer(fuzz_xsens_frames SOURCES fuzz_xsens_frames.cpp
  ${ROAMER_CAN_DIR}/src/can_frame.cpp ${ROAMER_CAN_DIR}/src/xsens.cpp
  ${ROAMER_CAN_DIR}/src/xsens_assembler.cpp ${ROAMER_CAN_DIR}/src/sensor_clock.cpp
  ${ROAMER_CAN_DIR}/src/xsens_imu_pipeline.cpp)
