# Block (de)compression for recording containers: zstd and lz4 (frame format) for MCAP chunks,
# bz2 and lz4 for ROS 1 bag chunks. Debian libzstd-dev, liblz4-dev, libbz2-dev.
find_library(ROAMER_ZSTD_LIB zstd REQUIRED)
find_library(ROAMER_LZ4_LIB lz4 REQUIRED)
find_library(ROAMER_BZ2_LIB bz2 REQUIRED)
roamer_library(roamer_compression
  SOURCES src/compression.cpp
  PUBLIC_LIBS roamer_core
  PRIVATE_LIBS ${ROAMER_ZSTD_LIB} ${ROAMER_LZ4_LIB} ${ROAMER_BZ2_LIB})
