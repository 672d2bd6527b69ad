# roamer_sim: the simulated drive (terrain, route, vehicle dynamics, truth) and the sensor models
# (IMU, LiDAR odometry, radar scene and beam synthesis). Pure C++: no DDS, no files parsed.
# Sources are globbed so the radar synthesis files (src/radar_*.cpp) join the same target.
file(GLOB ROAMER_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
roamer_library(roamer_sim
  SOURCES ${ROAMER_SIM_SOURCES}
  PUBLIC_LIBS roamer_core roamer_formats)
