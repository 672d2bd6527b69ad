# libFuzzer targets (clang only), one per parser that takes outside bytes. Built in their own
# build dir, where ROAMER_BUILD_FUZZERS instruments every library (see the top-level
# CMakeLists.txt), so the targets link the very libraries the services use:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DROAMER_BUILD_FUZZERS=ON
#   cmake --build build-fuzz --target fuzzers
#   build-fuzz/tests/fuzz/fuzz_tum_line -max_total_time=60 NEW_DIR tests/fuzz/corpus/fuzz_tum_line
# (new inputs go to NEW_DIR, the committed seed corpus is only read). tools/roamer test runs each
# for ROAMER_FUZZ_SECONDS from tests/fuzz/corpus/<target>/.
if(NOT ROAMER_BUILD_FUZZERS)
  return()
endif()
add_custom_target(fuzzers)
function(roamer_fuzzer NAME)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${NAME} ${NAME}.cpp)
  target_compile_options(${NAME} PRIVATE ${ROAMER_WARNINGS})
  target_link_options(${NAME} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${NAME} PRIVATE ${ARG_LIBS})
  roamer_use_pch(${NAME} exe)
  add_dependencies(fuzzers ${NAME})
endfunction()
roamer_fuzzer(fuzz_candump_line LIBS roamer_can)
roamer_fuzzer(fuzz_xsens_frames LIBS roamer_can)
roamer_fuzzer(fuzz_lidar_datagram LIBS roamer_lidar)
roamer_fuzzer(fuzz_tum_line LIBS roamer_formats)
roamer_fuzzer(fuzz_beam_record LIBS roamer_formats)
roamer_fuzzer(fuzz_beam_file LIBS roamer_formats)
roamer_fuzzer(fuzz_yaml_params LIBS roamer_config)
roamer_fuzzer(fuzz_mcap_reader LIBS roamer_mcap)
