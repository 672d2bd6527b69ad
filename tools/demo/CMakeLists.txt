# The demo's and the fault-injection suite's DDS-side recorder of the estimate.
roamer_executable(roamer_state_logger SOURCES state_logger.cpp LIBS roamer_transport roamer_cli)
# IMU sample → State latency as a subscriber on the IMU's host sees it (the multi-host benchmark).
roamer_executable(roamer_latency_probe SOURCES latency_probe.cpp LIBS roamer_transport NO_INSTALL)
