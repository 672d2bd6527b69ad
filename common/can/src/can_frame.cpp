#include "roamer/can/can_frame.h"

namespace roamer::can {

bool IsValidFdLength(uint8_t len) {
  if (len <= 8) return true;
  switch (len) {
    case 12:
    case 16:
    case 20:
    case 24:
    case 32:
    case 48:
    case 64:
      return true;
    default:
      return false;
  }
}

}  // namespace roamer::can
