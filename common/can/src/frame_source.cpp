#include "roamer/can/frame_source.h"

#include <linux/can/error.h>

namespace roamer::can {

void CountErrorFrame(const CanFrame& f, SourceCounters* c) {
  if (!f.error) return;
  ++c->error_frames;
  bool known = false;
  if (f.id & CAN_ERR_BUSOFF) {
    ++c->bus_off;
    known = true;
  }
  if (f.id & CAN_ERR_CRTL) {
    ++c->controller_problems;
    known = true;
  }
  if (f.id & CAN_ERR_PROT) {
    ++c->protocol_violations;
    known = true;
  }
  if (!known) ++c->other_errors;
}

}  // namespace roamer::can
