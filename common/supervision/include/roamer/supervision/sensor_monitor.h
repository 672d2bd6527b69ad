#pragma once
// Per-sensor health state machine of the supervisor:
//
//   OK --(no message for > timeout, or the writer lost liveliness)--> DROPOUT
//   DROPOUT --(a message arrives)--> RECOVERING
//   RECOVERING --(recover_count messages in a row, each within timeout of the last)--> OK
//   RECOVERING --(silence > timeout)--> DROPOUT
//   OK/RECOVERING --(SetDegraded(true))--> DEGRADED --(SetDegraded(false))--> RECOVERING
//
// Late versus silent. A starved host (the sensor's driver, the network, or this supervisor) delays
// samples without losing them: they arrive in bursts, each far behind its own sample time. That is
// not a dropout, and declaring one makes the estimator drop a sensor that is still measuring.
//   lag = arrival (on the caller's clock) − the sample's stamp, kept for the newest message.
//   OK/RECOVERING/UNKNOWN --(a message with lag > late_lag_s)--> LATE
//   LATE --(recover_count messages in a row with lag <= late_lag_s, each timely)--> OK
//   silence > timeout while LATE, or while the caller says the host is starved (SetHostStarved)
//        --> LATE ("no message for ..."), and only silence > silent_timeout_s --> DROPOUT (silent)
//   DROPOUT --(a message sampled during the silence, lag > late_lag_s)--> LATE: it was late
// A sensor that was on time and goes quiet (a killed process, a cut cable) is still a DROPOUT
// after timeout_s, as before. OnMessage without a stamp never makes a sensor late.
//
// Time: every call passes `now_ns` on one clock chosen by the caller. The supervisor uses the
// sample clock (newest IMU sample stamp) so that detection is independent of the replay rate and
// of host load, and falls back to host time scaled by the replay rate when the IMU itself is
// silent. Arrival times are recorded on the same clock.
#include <cstdint>
#include <string>

#include "roamer/core/status.h"

namespace roamer::supervision {

enum class SensorHealth : uint8_t {
  kOk = 0, kDegraded = 1, kDropout = 2, kRecovering = 3, kUnknown = 4,
  kLate = 5,  ///< samples arrive, but far behind their sample time (host starved): not a dropout
};
const char* ToString(SensorHealth h);

struct SensorMonitorParams {
  double timeout_s = 0.25;     ///< silence longer than this is a dropout (e.g. 2.5 LiDAR periods)
  int recover_count = 5;       ///< consecutive timely messages to leave RECOVERING
  double rate_window_s = 2.0;  ///< window of the reported message rate
  double late_lag_s = 0.4;     ///< arrival − stamp above this is late [s]
  double silent_timeout_s = 1.0;  ///< silence of a late sensor (or on a starved host) before a dropout [s]
  Status Validate() const;
};

class SensorMonitor {
 public:
  SensorMonitor(std::string name, const SensorMonitorParams& p);

  /// A message arrived at `now_ns` (no stamp: never late).
  void OnMessage(int64_t now_ns);
  /// A message sampled at stamp_ns arrived at now_ns (same clock).
  void OnMessage(int64_t now_ns, int64_t stamp_ns);
  /// The caller's verdict that this host is starved (e.g. its own loop ran far too late): a
  /// silence then makes the sensor LATE, and a DROPOUT only after silent_timeout_s.
  void SetHostStarved(bool starved) { host_starved_ = starved; }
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
  /// Lag (arrival − stamp) of the newest stamped message [s] (0 before one).
  double lag_s() const { return lag_s_; }
  /// Times the sensor entered LATE / DROPOUT (silent).
  uint64_t late_count() const { return late_count_; }
  uint64_t silent_count() const { return silent_count_; }

 private:
  /// Books one arrival (time, liveliness, rate window); true if within timeout_s of the previous.
  bool CountArrival(int64_t now_ns);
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
  double lag_s_ = 0.0;
  bool host_starved_ = false;
  bool late_was_silence_ = false;  ///< LATE entered from a DROPOUT by samples sampled during it
  int64_t last_stamp_ns_ = -1;
  uint64_t late_count_ = 0, silent_count_ = 0;
};

}  // namespace roamer::supervision
