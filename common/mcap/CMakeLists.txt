# MCAP recording container (https://mcap.dev/spec, major version 0): a pure writer and a strict
# reader. No DDS, no compression library: chunks are written uncompressed, and the reader says so
# clearly when it meets an lz4/zstd chunk from another writer.
roamer_library(roamer_mcap
  SOURCES src/format.cpp src/crc32.cpp src/writer.cpp src/reader.cpp src/idl_resolve.cpp
  PUBLIC_LIBS roamer_core)
