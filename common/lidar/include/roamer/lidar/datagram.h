#pragma once
// The UDP datagram an external LiDAR odometry sends to the bridge: one pose per datagram,
// little-endian, packed, no padding. Documented in common/lidar/README.md ("Datagram format").
//
//   off  size  type       field
//     0     4  u32        magic 0x4F444C52 (the bytes "RLDO")
//     4     2  u16        version = 1
//     6     2  u16        flags: bit 0 covariance present, bit 1 upstream reset; others must be 0
//     8     4  u32        sequence number (+1 per pose; going back = upstream restart)
//    12     8  i64        stamp_ns: scan sample time on the host clock [ns]
//    20    24  f64[3]     position of L in the odometry frame O, x y z [m]
//    44    32  f64[4]     rotation L → O, unit quaternion x y z w
//    76     4  f32        quality 0 … 1
//    80   288  f64[36]    (only if flag bit 0) covariance of the increment since the previous
//                         pose, 6×6 row-major, [rot (rad); trans (m)], LiDAR frame
//  80/368   4  u32        CRC-32 (IEEE 802.3, as zlib's crc32) of all preceding bytes
//
// Total 84 bytes without covariance, 372 with.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "roamer/lidar/lidar_types.h"

namespace roamer::lidar {

constexpr uint32_t kDatagramMagic = 0x4F444C52u;  // "RLDO" in memory order
constexpr uint16_t kDatagramVersion = 1;
constexpr uint16_t kDatagramFlagCovariance = 1u << 0;
constexpr uint16_t kDatagramFlagReset = 1u << 1;
constexpr size_t kDatagramSizeNoCov = 84;
constexpr size_t kDatagramSizeWithCov = 372;

/// Why a datagram was not decoded (counted by the source).
enum class DatagramError : uint8_t {
  kNone = 0,
  kWrongSize = 1,  ///< size is neither 84 nor 372, or does not match the flags
  kBadMagic = 2,
  kBadVersion = 3,
  kUnknownFlags = 4,  ///< reserved flag bits set
  kBadCrc = 5,
  kNonFinite = 6,      ///< NaN/Inf in position, quaternion, quality or covariance
  kBadCovariance = 7,  ///< not symmetric or a negative variance
  kBadQuality = 8,     ///< quality outside [0, 1]
  kOutOfRange = 9,     ///< stamp not positive, or a position component beyond ±1e7 m
  kCount = 10,
};
const char* ToString(DatagramError e);

/// CRC-32/ISO-HDLC (reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
uint32_t Crc32(const uint8_t* data, size_t size);

/// Serialises a sample (covariance included iff has_covariance; reset flag from reset_flag).
/// The quaternion is written as given (not normalised), so tests can build bad poses.
std::vector<uint8_t> EncodeLidarDatagram(const LidarPoseSample& s);

/// Parses one datagram. Never reads beyond `size`; on error `*out` is untouched.
DatagramError DecodeLidarDatagram(const uint8_t* data, size_t size, LidarPoseSample* out);

}  // namespace roamer::lidar
