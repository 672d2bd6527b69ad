#pragma once
// Time conventions. Every sample carries stamp_ns: the sensor's sample time mapped to the host
// clock (CLOCK_REALTIME epoch), int64 nanoseconds. Durations in code are seconds as double with a
// _s suffix, or int64 nanoseconds with a _ns suffix.
#include <cmath>
#include <cstdint>
#include <ctime>

namespace roamer {

constexpr int64_t kNsPerSecond = 1'000'000'000;
constexpr int64_t kNsPerMs = 1'000'000;

inline double NsToSeconds(int64_t ns) { return static_cast<double>(ns) * 1e-9; }
inline int64_t SecondsToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
/// Seconds from a to b (b - a).
inline double DeltaSeconds(int64_t a_ns, int64_t b_ns) { return NsToSeconds(b_ns - a_ns); }

/// A clock's reading in int64 nanoseconds (CLOCK_REALTIME: the epoch of every stamp_ns;
/// CLOCK_MONOTONIC: intervals, never steps).
inline int64_t ClockNs(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}
inline int64_t RealtimeNowNs() { return ClockNs(CLOCK_REALTIME); }
inline int64_t MonotonicNowNs() { return ClockNs(CLOCK_MONOTONIC); }

}  // namespace roamer
