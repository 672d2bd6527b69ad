#pragma once
// Per-sensor health state machine of the supervisor:
//
//   OK --(no message for > timeout, or the writer lost liveliness)--> DROPOUT
//   DROPOUT --(a message arrives)--> RECOVERING
//   RECOVERING --(recover_count messages in a row, each within timeout of the last)--> OK
//   RECOVERING --(silence > timeout)--> DROPOUT
//   OK/RECOVERING --(SetDegraded(true))--> DEGRADED --(SetDegraded(false))--> RECOVERING
//
// Time: every call passes `now_ns` on one clock chosen by the caller. The supervisor uses the
// sample clock (newest IMU sample stamp) so that detection is independent of the replay rate and
// of host load, and falls back to host time scaled by the replay rate when the IMU itself is
// silent. Arrival times are recorded on the same clock.
#include <cstdint>
#include <string>

#include "roamer/core/status.h"

namespace roamer::supervision {

enum class SensorHealth : uint8_t { kOk = 0, kDegraded = 1, kDropout = 2, kRecovering = 3, kUnknown = 4 };
const char* ToString(SensorHealth h);

struct SensorMonitorParams {
  double timeout_s = 0.25;     ///< silence longer than this is a dropout (e.g. 2.5 LiDAR periods)
  int recover_count = 5;       ///< consecutive timely messages to leave RECOVERING
  double rate_window_s = 2.0;  ///< window of the reported message rate
  Status Validate() const;
};

class SensorMonitor {
 public:
  SensorMonitor(std::string name, const SensorMonitorParams& p);

  /// A message arrived at `now_ns`.
  void OnMessage(int64_t now_ns);
  /// The middleware reports the writer's liveliness (false = lost: killed or frozen process).
  void OnLiveliness(bool alive, int64_t now_ns);
  /// Consistency verdict from a content check (e.g. LiDAR vs radar speed).
  void SetDegraded(bool degraded, const std::string& reason, int64_t now_ns);
  /// Advances time-driven transitions; returns true if the state changed.
  bool Tick(int64_t now_ns);

  SensorHealth state() const { return state_; }
  int64_t since_ns() const { return since_ns_; }
  const std::string& reason() const { return reason_; }
  const std::string& name() const { return name_; }
  /// Messages per second over the rate window ending at the last Tick.
  double rate_hz() const { return rate_hz_; }
  /// Seconds since the last message at the last Tick (−1 before the first message).
  double staleness_s() const { return staleness_s_; }
  uint64_t transitions() const { return transitions_; }

 private:
  void Enter(SensorHealth s, int64_t now_ns, std::string reason);

  std::string name_;
  SensorMonitorParams p_;
  SensorHealth state_ = SensorHealth::kUnknown;
  int64_t since_ns_ = 0;
  std::string reason_ = "no message yet";
  int64_t last_msg_ns_ = -1;
  int consecutive_ = 0;
  bool degraded_ = false;
  bool alive_ = true;
  double rate_hz_ = 0.0;
  double staleness_s_ = -1.0;
  uint64_t window_count_ = 0;
  int64_t window_start_ns_ = -1;
  uint64_t transitions_ = 0;
};

}  // namespace roamer::supervision
