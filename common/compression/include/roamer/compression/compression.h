#pragma once
// Whole-block compression as recording containers use it: the caller knows the uncompressed size
// from the container (MCAP chunk uncompressed_size, ROS 1 chunk `size`), so decompression is
// bounded by it and fails when the data decompress to any other length.
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/core/status.h"

namespace roamer::compression {

enum class Codec : uint8_t {
  kNone = 0,
  kZstd,  ///< zstd frame (MCAP "zstd")
  kLz4,   ///< LZ4 frame format (MCAP "lz4"; ROS 1 "lz4", whose roslz4 stream is an LZ4 frame)
  kBz2,   ///< bzip2 stream (ROS 1 "bz2")
};

const char* ToString(Codec c);

/// Decompresses exactly `expected_size` bytes; an error says why (corrupt, wrong size).
[[nodiscard]] Status Decompress(Codec codec, const uint8_t* data, size_t size, uint64_t expected_size,
                                std::vector<uint8_t>* out);
/// Compresses a block (default levels).
[[nodiscard]] Status Compress(Codec codec, const uint8_t* data, size_t size, std::vector<uint8_t>* out);

}  // namespace roamer::compression
