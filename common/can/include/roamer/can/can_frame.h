#pragma once
// One CAN (classic or FD) frame as seen on the bus, independent of SocketCAN's struct can_frame so
// that the core, the candump format and the simulator need no Linux headers.
#include <cstdint>
#include <string>

namespace roamer::can {

/// Largest 11-bit (standard) identifier.
constexpr uint32_t kMaxStandardId = 0x7FF;
/// Largest 29-bit (extended) identifier.
constexpr uint32_t kMaxExtendedId = 0x1FFFFFFF;
/// Payload limits: classic CAN carries up to 8 bytes, CAN FD up to 64.
constexpr uint8_t kMaxClassicLen = 8;
constexpr uint8_t kMaxFdLen = 64;
/// CAN FD flags as in linux/can.h (carried in CanFrame::fd_flags).
constexpr uint8_t kFdFlagBrs = 0x01;  ///< bit-rate switch
constexpr uint8_t kFdFlagEsi = 0x02;  ///< error state indicator
constexpr uint8_t kFdFlagFdf = 0x04;  ///< FD frame (set by newer kernels/can-utils)

/// A CAN frame. `id` is the bare identifier (no EFF/RTR/ERR flag bits); for error frames it holds
/// the error class bits (linux/can/error.h CAN_ERR_*), and data[] the error details.
struct CanFrame {
  uint32_t id = 0;        ///< 11-bit or 29-bit identifier, or error class bits if `error`
  bool extended = false;  ///< 29-bit identifier (CAN_EFF_FLAG)
  bool rtr = false;       ///< remote transmission request (classic CAN only)
  bool error = false;     ///< error frame (CAN_ERR_FLAG), reported by the controller/driver
  bool fd = false;        ///< CAN FD frame
  uint8_t len = 0;        ///< payload length [bytes]: 0..8 classic, FD lengths 0..64
  uint8_t data[64] = {};  ///< payload, big-endian fields as sent by the sensor
  uint8_t fd_flags = 0;   ///< CAN FD flags (kFdFlagBrs | kFdFlagEsi), only if `fd`
};

/// A frame with its receive stamp and the interface it came from.
struct TimedFrame {
  int64_t stamp_ns = 0;  ///< receive time on the host clock (CLOCK_REALTIME) [ns]
  std::string iface;     ///< interface name, e.g. "can0"
  CanFrame frame;
};

/// True if `len` is a length a CAN FD frame can carry (0..8, 12, 16, 20, 24, 32, 48, 64).
bool IsValidFdLength(uint8_t len);

}  // namespace roamer::can
