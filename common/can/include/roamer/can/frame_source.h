#pragma once
// CanFrameSource: where CAN frames come from (a SocketCAN interface or a candump log), behind one
// interface so the service and the tests do not care.
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/can/can_frame.h"

namespace roamer::can {

enum class ReadOutcome : uint8_t {
  kFrames = 0,       ///< frames were appended
  kTimeout = 1,      ///< nothing within the timeout (the caller may stop, then call again)
  kEndOfStream = 2,  ///< a finite source (log) is exhausted
  kFatal = 3,        ///< the source cannot work (reason given), e.g. no AF_CAN in the kernel
};

struct ReadResult {
  ReadOutcome outcome = ReadOutcome::kTimeout;
  std::string reason;  ///< for kFatal
};

/// Monotonic counts since construction.
struct SourceCounters {
  uint64_t frames = 0;               ///< frames delivered (data and error frames)
  uint64_t error_frames = 0;         ///< error frames (CAN_ERR_FLAG)
  uint64_t bus_off = 0;              ///< error frames reporting bus-off
  uint64_t controller_problems = 0;  ///< error frames reporting controller problems (CAN_ERR_CRTL)
  uint64_t protocol_violations = 0;  ///< error frames reporting protocol violations
  uint64_t other_errors = 0;    ///< other error classes (ACK, lost arbitration, transceiver...)
  uint64_t kernel_drops = 0;    ///< frames the socket dropped (SO_RXQ_OVFL)
  uint64_t interface_down = 0;  ///< times the interface went away (ENETDOWN/ENODEV/...)
  uint64_t reconnects = 0;      ///< successful re-opens after the interface came back
  uint64_t parse_errors = 0;    ///< log lines that did not parse
  uint64_t out_of_order_stamps = 0;  ///< log stamps earlier than the previous line's
};

class CanFrameSource {
 public:
  virtual ~CanFrameSource() = default;
  /// Appends the frames available within `timeout_ms` (waits at most that long).
  virtual ReadResult Read(std::vector<TimedFrame>* out, int timeout_ms) = 0;
  virtual const SourceCounters& counters() const = 0;
  /// Notable events since the last call, one line each (e.g. "imu.candump:17: id 'XYZ' ...").
  virtual std::vector<std::string> TakeMessages() = 0;
  /// One line naming the source, for logs.
  virtual std::string Describe() const = 0;
};

/// Updates the error counters of `c` from one error frame (linux/can/error.h classes).
void CountErrorFrame(const CanFrame& f, SourceCounters* c);

}  // namespace roamer::can
