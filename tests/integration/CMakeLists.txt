# The fault-injection suite: all five services as processes on a private DDS domain, a simulated
# drive replayed through them, process faults injected. Serial: it measures timing.
add_test(NAME fault_injection
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_faults.py --build ${CMAKE_BINARY_DIR}
          --datasets ${CMAKE_BINARY_DIR}/datasets --out ${CMAKE_BINARY_DIR}/faults --rate 1.25)
set_tests_properties(fault_injection PROPERTIES LABELS integration TIMEOUT 1200 RUN_SERIAL TRUE
  FIXTURES_REQUIRED "dataset_default_s1;dataset_lidar_degraded_s1")

# The service set on three hosts (network namespaces joined by a bridge) over Fast DDS discovery
# servers: a link cut, the primary discovery server killed, a service restarted. Root
# only; skipped (exit 77) where network namespaces are not permitted. Serial: it measures timing.
add_test(NAME multihost_discovery_server
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_multihost.py --build ${CMAKE_BINARY_DIR}
          --dataset ${CMAKE_BINARY_DIR}/datasets/default_s1 --out ${CMAKE_BINARY_DIR}/multihost --rate 1.25)
set_tests_properties(multihost_discovery_server PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE
  SKIP_RETURN_CODE 77 FIXTURES_REQUIRED dataset_default_s1)

# The service set under a CPU hog on every core (stress-ng, normal priority): the default drive at
# 1x with the LiDAR bridge killed 50-80 s, then an overload on purpose (4x replay); the State never
# stops, accuracy within 1.5x of the quiet (offline) run, no false radar dropout, the overload shown.
# Serial: it loads every core and measures timing.
add_test(NAME load_under_cpu_hog
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_load.py --build ${CMAKE_BINARY_DIR}
          --datasets ${CMAKE_BINARY_DIR}/datasets --out ${CMAKE_BINARY_DIR}/load)
set_tests_properties(load_under_cpu_hog PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE
  FIXTURES_REQUIRED "dataset_default_s1;radar_default_s1")
