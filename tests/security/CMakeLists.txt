# DDS-Security (README "Security"): a probe participant that tries to inject and to listen.
roamer_executable(roamer_security_probe SOURCES security_probe.cpp LIBS roamer_transport NO_INSTALL)
