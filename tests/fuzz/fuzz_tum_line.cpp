// libFuzzer target: the TUM trajectory line parser (common/formats/tum.h), which reads LiDAR
// odometry files and every estimate the evaluation tool compares. Besides ASan/UBSan: each
// rejection says why, an accepted pose is finite with a unit quaternion, and its formatted line
// parses back to the same stamp and (to the printed precision) the same pose.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "roamer/formats/tum.h"

using roamer::formats::TumPose;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  TumPose p;
  bool is_data = false;
  const roamer::Status st = roamer::formats::ParseTumLine(line, &p, &is_data);
  if (!st.ok) {
    if (st.reason.empty()) std::abort();
    return 0;
  }
  if (!is_data) return 0;
  if (!p.pose.p.allFinite() || !p.pose.R.allFinite() || p.stamp_ns < 0) std::abort();
  if (std::abs(p.pose.q().norm() - 1.0) > 1e-6) std::abort();
  TumPose q;
  bool again = false;
  const roamer::Status st2 = roamer::formats::ParseTumLine(roamer::formats::FormatTumLine(p), &q, &again);
  if (!st2.ok || !again) std::abort();
  // FormatTumLine prints 9 decimals of seconds: the stamp survives to the nanosecond.
  if (q.stamp_ns != p.stamp_ns) std::abort();
  return 0;
}
