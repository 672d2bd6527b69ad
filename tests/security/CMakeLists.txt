# DDS-Security (README "Security"): a probe participant that tries to inject and to listen, the
# start-up checks, the whole drive under the secure profile, and the cost benchmark.
roamer_executable(roamer_security_probe SOURCES security_probe.cpp LIBS roamer_transport NO_INSTALL)
roamer_executable(bench_security SOURCES bench_security.cpp LIBS roamer_transport NO_INSTALL)

add_test(NAME test_security_startup
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_security_startup.py --build ${CMAKE_BINARY_DIR}
          --dataset ${CMAKE_BINARY_DIR}/datasets/default_s1 --out ${CMAKE_BINARY_DIR}/security_startup)
set_tests_properties(test_security_startup PROPERTIES LABELS integration TIMEOUT 300
  FIXTURES_REQUIRED dataset_default_s1)

# (a) the whole default drive twice (plain, secure) in real time and the results compared. Real
# time rather than faster: on a loaded 2-core host a faster replay starved the services of CPU.
add_test(NAME test_security_drive
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_security_drive.py --part results
          --build ${CMAKE_BINARY_DIR} --dataset ${CMAKE_BINARY_DIR}/datasets/default_s1
          --out ${CMAKE_BINARY_DIR}/security_results --rate 1.0)
set_tests_properties(test_security_drive PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL TRUE
  FIXTURES_REQUIRED dataset_default_s1)
# (b)-(d): 45 s of the drive under the secure profile with an unauthenticated attacker, probes with
# valid identities and tcpdump on loopback (needs root), 20 s plain for the controls.
add_test(NAME test_security_attack
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_security_drive.py --part attack
          --build ${CMAKE_BINARY_DIR} --dataset ${CMAKE_BINARY_DIR}/datasets/default_s1
          --out ${CMAKE_BINARY_DIR}/security_attack --rate 1.0)
set_tests_properties(test_security_attack PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE
  FIXTURES_REQUIRED dataset_default_s1)
