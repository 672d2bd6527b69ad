# Estimation core: IMU preintegration, factors, marginalisation, fixed-lag smoother (no DDS).
file(GLOB_RECURSE ROAMER_ESTIMATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
roamer_library(roamer_estimation
  SOURCES ${ROAMER_ESTIMATION_SOURCES}
  PUBLIC_LIBS roamer_core roamer_formats Ceres::ceres
  PCH_HEADERS <ceres/ceres.h>)
