# The demo's and the fault-injection suite's DDS-side recorder of the estimate.
roamer_executable(roamer_state_logger SOURCES state_logger.cpp LIBS roamer_transport roamer_cli)
