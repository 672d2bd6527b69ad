#pragma once
// The `service:` map every service file has (the skeleton's keys: roamer/service/service.h), as
// one parameter table (roamer/core/param_table.h). No DDS here (library roamer_realtime), so the
// area loaders' *File() functions read the map through it and their Finish() checks whole files.
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/core/param_table.h"
#include "roamer/service/log.h"
#include "roamer/service/realtime.h"

namespace roamer {
template <>
struct EnumNames<service::LogLevel> {
  static constexpr std::pair<service::LogLevel, const char*> kValues[] = {
      {service::LogLevel::kDebug, "debug"},
      {service::LogLevel::kInfo, "info"},
      {service::LogLevel::kWarn, "warn"},
      {service::LogLevel::kError, "error"}};
};
}  // namespace roamer

namespace roamer::service {

struct ServiceParams {
  int domain_id = 0;                      ///< DDS domain (ROAMER_DOMAIN_ID / --domain override it)
  double health_period_s = 1.0;           ///< ServiceHealth heartbeat period [s]
  LogLevel log_level = LogLevel::kInfo;   ///< lowest level logged
  std::string profiles_file;              ///< Fast DDS XML profiles (empty: the built-in QoS)
  RealtimeParams realtime;                ///< `service.realtime` (realtime.h)
  Status Validate() const;
};

/// Keys relative to `service:`; the realtime rows included (their `cpus` lists are read apart).
const ParamTable<ServiceParams>& ServiceParamTable();

/// Reads the `service:` map of a file rooted at `root`; domain_id and health_period_s are
/// required when the map is there. A file without the map gets the defaults. Throws ConfigError
/// naming the key.
ServiceParams LoadServiceParams(const config::ParamReader& root);

}  // namespace roamer::service
