#pragma once
// systemd readiness and watchdog (Type=notify, WatchdogSec=) through libsystemd's sd_notify.
// Without NOTIFY_SOCKET (not under systemd) every call is a no-op.
#include <cstdint>

namespace roamer::service {

class SystemdNotifier {
 public:
  SystemdNotifier();
  /// Watchdog interval requested by systemd (WATCHDOG_USEC), 0 if none.
  uint64_t watchdog_usec() const { return watchdog_usec_; }
  bool enabled() const;
  void Ready();
  void Stopping();
  void Status(const char* text);
  /// Sends WATCHDOG=1 if at least a third of the interval has passed since the last ping.
  void MaybePingWatchdog(int64_t now_ns);

 private:
  uint64_t watchdog_usec_ = 0;
  int64_t last_ping_ns_ = 0;
};

}  // namespace roamer::service
