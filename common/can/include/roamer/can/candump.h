#pragma once
// The can-utils candump log format (`candump -l` files, `candump -L` lines), as written by
// can-utils lib.c sprint_canframe():
//
//   (1700000000.000100) can0 034#0000FF0009CF      classic, 11-bit id (3 hex digits)
//   (1700000000.000100) can0 1234ABCD#11223344     classic, 29-bit id (8 hex digits)
//   (1700000000.000100) can0 123#R                 remote frame (optionally R<dlc>)
//   (1700000000.000100) can0 123##1AABBCC          CAN FD: '##', one flags nibble, data
//   (1700000000.000100) can0 20000004#0004000000000000  error frame: CAN_ERR_FLAG in the id
//
// Data bytes may be separated by '.', a trailing direction token (R/T, `candump -x`) is accepted.
#include <string>

#include "roamer/can/can_frame.h"
#include "roamer/core/status.h"

namespace roamer::can {

/// CAN_ERR_FLAG as it appears in the 8-digit id of an error frame.
constexpr uint32_t kCandumpErrFlag = 0x20000000;

/// Formats one log line (no trailing newline). Stamps are rounded to the nearest microsecond;
/// stamps before the epoch are not representable in the format (the result will not parse).
std::string FormatCandumpLine(const TimedFrame& f);

/// Parses one log line into *out. Trailing "\r"/"\n" and whitespace are ignored. On failure *out
/// is unspecified and the reason names what was wrong (e.g. "id '8FF' exceeds 11 bits").
Status ParseCandumpLine(const std::string& line, TimedFrame* out);

}  // namespace roamer::can
