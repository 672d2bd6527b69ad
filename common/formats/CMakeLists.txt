# File formats: TUM trajectories, datasets, beam files, candump logs live in their own libraries
# where they belong; this one holds the shared, dependency-free ones. Each format adds its
# src/<format>.cpp here (globbed).
file(GLOB ROAMER_FORMATS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
roamer_library(roamer_formats SOURCES ${ROAMER_FORMATS_SOURCES} PUBLIC_LIBS roamer_core)
