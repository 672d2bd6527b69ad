// libFuzzer target: the candump line parser. Besides not crashing (ASan/UBSan), a line that
// parses must format to a canonical line that parses to the same frame (round trip).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "roamer/can/candump.h"

using roamer::can::TimedFrame;

static bool Same(const TimedFrame& a, const TimedFrame& b) {
  const auto& x = a.frame;
  const auto& y = b.frame;
  if (a.stamp_ns != b.stamp_ns || a.iface != b.iface) return false;
  if (x.id != y.id || x.extended != y.extended || x.rtr != y.rtr || x.error != y.error ||
      x.fd != y.fd || x.len != y.len || x.fd_flags != y.fd_flags) {
    return false;
  }
  return x.rtr || std::memcmp(x.data, y.data, x.len) == 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  TimedFrame f;
  const roamer::Status st = roamer::can::ParseCandumpLine(line, &f);
  if (!st.ok) {
    if (st.reason.empty()) std::abort();  // every rejection must say why
    return 0;
  }
  if (f.frame.len > (f.frame.fd ? 64 : 8)) std::abort();
  const std::string canonical = roamer::can::FormatCandumpLine(f);
  TimedFrame g;
  const roamer::Status st2 = roamer::can::ParseCandumpLine(canonical, &g);
  if (!st2.ok || !Same(f, g)) {
    // Interface names with characters that format cannot carry back (none today) would land here.
    std::abort();
  }
  return 0;
}
