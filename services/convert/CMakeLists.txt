# roamer_msg_convert: topic sample → core measurement, once per message type, for every subscriber
# (the fusion smoother, tests, tools). Each producer keeps its own ToMsg in its converter.
roamer_library(roamer_msg_convert SOURCES convert.cpp PUBLIC_LIBS roamer_idl roamer_core)
