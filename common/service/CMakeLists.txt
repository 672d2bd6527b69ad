# Thread scheduling, affinity and memory locking per thread role, and the `service:` map's table
# (service_params.h): no DDS, unit-tested alone.
roamer_library(roamer_realtime
  SOURCES src/realtime.cpp src/service_params.cpp
  PUBLIC_LIBS roamer_config_core)

# The one skeleton every service main uses: config, signals, systemd notify/watchdog, health.
roamer_library(roamer_service
  SOURCES src/service.cpp src/systemd_notify.cpp src/log.cpp src/replay_gate.cpp
  PUBLIC_LIBS roamer_transport roamer_config_core roamer_core roamer_realtime PkgConfig::SYSTEMD)
