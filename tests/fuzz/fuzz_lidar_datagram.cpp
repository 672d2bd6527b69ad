// libFuzzer target: the LiDAR odometry UDP datagram decoder (common/lidar/datagram.h). Besides
// ASan/UBSan: every rejection has a reason in range, and a datagram that decodes re-encodes to
// bytes that decode to the same sample (the codec is lossless for what it accepts).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "roamer/lidar/datagram.h"

using namespace roamer::lidar;

static void Check(const uint8_t* data, size_t size) {
  LidarPoseSample s;
  const DatagramError e = DecodeLidarDatagram(data, size, &s);
  if (e != DatagramError::kNone) {
    if (static_cast<int>(e) >= static_cast<int>(DatagramError::kCount)) std::abort();
    if (ToString(e) == nullptr || ToString(e)[0] == '\0') std::abort();
    return;
  }
  if (size != kDatagramSizeNoCov && size != kDatagramSizeWithCov) std::abort();
  const std::vector<uint8_t> again = EncodeLidarDatagram(s);
  if (again.size() != size || std::memcmp(again.data(), data, size) != 0) std::abort();
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Check(data, size);
  // Random bytes almost never carry a matching CRC: decode a copy with the CRC made right too, so
  // the checks behind it (flags, finiteness, covariance, quality) see mutated values.
  if (size == kDatagramSizeNoCov || size == kDatagramSizeWithCov) {
    std::vector<uint8_t> fixed(data, data + size);
    const uint32_t crc = Crc32(fixed.data(), size - 4);
    std::memcpy(fixed.data() + size - 4, &crc, 4);  // little-endian host, as the codec assumes
    Check(fixed.data(), size);
  }
  return 0;
}
