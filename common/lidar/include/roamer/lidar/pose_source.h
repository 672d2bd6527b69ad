#pragma once
// PoseSource: one interface for every way absolute LiDAR odometry poses reach the bridge (a TUM
// pose-stream file replayed in time, or UDP datagrams from a live odometry process).
#include <cstdint>
#include <map>
#include <string>

#include "roamer/lidar/lidar_types.h"

namespace roamer::lidar {

enum class PollStatus : uint8_t {
  kPose = 0,      ///< *out holds the next pose
  kTimeout = 1,   ///< nothing due within the timeout (poll again; lets the caller check stop)
  kRejected = 2,  ///< one malformed input (line/datagram) was dropped and counted
  kEnd = 3,       ///< the source is exhausted (end of file); UDP never ends
  kError = 4,     ///< I/O failure (last_error says why); the source is unusable
};

struct SourceStats {
  uint64_t inputs = 0;  ///< data lines / datagrams seen (comments and blank lines excluded)
  uint64_t poses = 0;   ///< of which decoded into a pose
  std::map<std::string, uint64_t> rejected;  ///< malformed inputs by reason
  std::string last_error;                    ///< the most recent rejection or I/O error, for logs
  uint64_t rejected_total() const {
    uint64_t n = 0;
    for (const auto& [k, v] : rejected) n += v;
    return n;
  }
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  /// Waits at most `timeout_ms` for the next pose (0 = do not wait).
  virtual PollStatus Next(LidarPoseSample* out, int timeout_ms) = 0;
  virtual const SourceStats& stats() const = 0;
  /// One line for start-up logs ("tum file x.tum, realtime ×1", "udp 127.0.0.1:47011").
  virtual std::string Describe() const = 0;
};

}  // namespace roamer::lidar
