#pragma once
// CRC-32 as MCAP uses it (the zlib/PNG/Ethernet CRC: reflected polynomial 0xEDB88320, initial
// value and final xor 0xFFFFFFFF). A stored value of 0 means "not computed" in MCAP.
#include <cstddef>
#include <cstdint>

namespace roamer::mcap {

/// Incremental CRC-32: Update() any number of times, then Value().
class Crc32 {
 public:
  void Update(const uint8_t* data, size_t size);
  uint32_t Value() const { return state_ ^ 0xFFFFFFFFu; }

 private:
  uint32_t state_ = 0xFFFFFFFFu;
};

/// CRC-32 of one buffer.
uint32_t ComputeCrc32(const uint8_t* data, size_t size);

}  // namespace roamer::mcap
