# DDS-Security (README "Security"): a probe participant that tries to inject and to listen, the
# start-up checks, the whole drive under the secure profile, and the cost benchmark.
roamer_executable(roamer_security_probe SOURCES security_probe.cpp LIBS roamer_transport NO_INSTALL)
roamer_executable(bench_security SOURCES bench_security.cpp LIBS roamer_transport NO_INSTALL)

add_test(NAME test_security_startup
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_security_startup.py --build ${CMAKE_BINARY_DIR}
          --dataset ${CMAKE_BINARY_DIR}/datasets/default_s1 --out ${CMAKE_BINARY_DIR}/security_startup)
set_tests_properties(test_security_startup PROPERTIES LABELS integration TIMEOUT 300
  FIXTURES_REQUIRED dataset_default_s1)

# Two replays of the default drive (plain, secure) in real time, with tcpdump on loopback (needs
# root). Real time rather than faster: on a loaded 2-core host a faster replay starved the services
# of CPU and the estimate of either profile diverged.
add_test(NAME test_security_drive
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_security_drive.py --build ${CMAKE_BINARY_DIR}
          --dataset ${CMAKE_BINARY_DIR}/datasets/default_s1 --out ${CMAKE_BINARY_DIR}/security_drive --rate 1.0)
set_tests_properties(test_security_drive PROPERTIES LABELS integration TIMEOUT 1200 RUN_SERIAL TRUE
  FIXTURES_REQUIRED dataset_default_s1)
