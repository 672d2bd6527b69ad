# The one skeleton every service main uses: config, signals, systemd notify/watchdog, health.
roamer_library(roamer_service
  SOURCES src/service.cpp src/systemd_notify.cpp src/log.cpp src/replay_gate.cpp
  PUBLIC_LIBS roamer_transport roamer_config_core roamer_core PkgConfig::SYSTEMD)
