#include "roamer/service/systemd_notify.h"

#include <systemd/sd-daemon.h>

#include <cstdlib>
#include <string>

namespace roamer::service {

SystemdNotifier::SystemdNotifier() {
  uint64_t usec = 0;
  // sd_watchdog_enabled checks WATCHDOG_USEC and WATCHDOG_PID (if set) against our pid.
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_usec_ = usec;
}

bool SystemdNotifier::enabled() const {
  const char* s = std::getenv("NOTIFY_SOCKET");
  return s && *s;
}

void SystemdNotifier::Ready() { sd_notify(0, "READY=1"); }
void SystemdNotifier::Stopping() { sd_notify(0, "STOPPING=1"); }
void SystemdNotifier::Status(const char* text) {
  const std::string s = std::string("STATUS=") + text;
  sd_notify(0, s.c_str());
}

void SystemdNotifier::MaybePingWatchdog(int64_t now_ns) {
  if (watchdog_usec_ == 0) return;
  const int64_t third_ns = static_cast<int64_t>(watchdog_usec_) * 1000 / 3;
  if (now_ns - last_ping_ns_ < third_ns) return;
  sd_notify(0, "WATCHDOG=1");
  last_ping_ns_ = now_ns;
}

}  // namespace roamer::service
