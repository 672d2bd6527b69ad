#pragma once
// Minimal structured logging to stderr (journald captures it under systemd):
// "<iso time> <service> <LEVEL> message".
#include <string>

namespace roamer::service {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

void SetLogIdentity(const std::string& service_name);
void SetLogLevel(LogLevel level);
void Log(LogLevel level, const std::string& message);
inline void LogInfo(const std::string& m) { Log(LogLevel::kInfo, m); }
inline void LogWarn(const std::string& m) { Log(LogLevel::kWarn, m); }
inline void LogError(const std::string& m) { Log(LogLevel::kError, m); }

}  // namespace roamer::service
