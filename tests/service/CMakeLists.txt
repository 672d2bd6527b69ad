# The service skeleton under a fake systemd: NOTIFY_SOCKET + WATCHDOG_USEC.
roamer_executable(roamer_test_service SOURCES test_service_main.cpp LIBS roamer_service NO_INSTALL)
roamer_test(test_service_notify SOURCES test_notify.cpp LIBS roamer_test_support LABELS integration TIMEOUT 60)
add_dependencies(test_service_notify roamer_test_service)
