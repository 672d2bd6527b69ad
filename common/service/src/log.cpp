#include "roamer/service/log.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>

namespace roamer::service {

namespace {
std::mutex g_mu;
std::string g_identity = "roamer";
LogLevel g_level = LogLevel::kInfo;
const char* Name(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug: return "DEBUG";
    case LogLevel::kInfo: return "INFO";
    case LogLevel::kWarn: return "WARN";
    case LogLevel::kError: return "ERROR";
  }
  return "?";
}
}  // namespace

void SetLogIdentity(const std::string& s) {
  std::lock_guard<std::mutex> l(g_mu);
  g_identity = s;
}
void SetLogLevel(LogLevel level) {
  std::lock_guard<std::mutex> l(g_mu);
  g_level = level;
}

void Log(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> l(g_mu);
  if (level < g_level) return;
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const int ms = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char ts[32];
  std::strftime(ts, sizeof ts, "%Y-%m-%dT%H:%M:%S", &tm);
  std::fprintf(stderr, "%s.%03dZ %s %s %s\n", ts, ms, g_identity.c_str(), Name(level), message.c_str());
  std::fflush(stderr);
}

}  // namespace roamer::service
