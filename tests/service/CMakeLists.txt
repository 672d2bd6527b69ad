# The service skeleton under a fake systemd: NOTIFY_SOCKET + WATCHDOG_USEC.
roamer_executable(roamer_test_service SOURCES test_service_main.cpp LIBS roamer_service NO_INSTALL)
roamer_test(test_service_notify SOURCES test_notify.cpp LIBS roamer_test_support LABELS integration TIMEOUT 60)
add_dependencies(test_service_notify roamer_test_service)
roamer_test(test_writer_tracker SOURCES test_writer_tracker.cpp LIBS roamer_service LABELS unit)
roamer_test(test_replay_gate SOURCES test_replay_gate.cpp LIBS roamer_service LABELS unit)
# The real services' --print-config (no bus) and duplicate-instance reports (private domain).
roamer_test(test_service_guards SOURCES test_service_guards.cpp
  LIBS roamer_transport roamer_test_support LABELS integration TIMEOUT 120)
add_dependencies(test_service_guards roamer_fusion_smoother roamer_supervisor roamer_radar_driver
  roamer_lidar_bridge roamer_imu_can_reader)
# service.realtime: config block, CPU lists, applying a policy (as root also the refusal of an
# unprivileged child). Threads only, no DDS.
roamer_test(test_realtime SOURCES test_realtime.cpp LIBS roamer_realtime LABELS unit)
