# MCAP recording container (https://mcap.dev/spec, major version 0): a pure writer and a strict
# reader. No DDS. Chunks uncompressed, zstd or lz4 (roamer_compression).
roamer_library(roamer_mcap
  SOURCES src/format.cpp src/crc32.cpp src/writer.cpp src/reader.cpp src/idl_resolve.cpp
  PUBLIC_LIBS roamer_core
  PRIVATE_LIBS roamer_compression)
