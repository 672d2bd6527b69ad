# roamer_can: CAN frames, the candump log format, Xsens MTi CAN decoding/encoding, sensor clock
# mapping and frame sources (SocketCAN, candump replay). No DDS, no YAML: the service and the
# loaders in common/config do that.
file(GLOB ROAMER_CAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
roamer_library(roamer_can SOURCES ${ROAMER_CAN_SOURCES} PUBLIC_LIBS roamer_core)
