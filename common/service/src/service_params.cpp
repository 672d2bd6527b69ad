#include "roamer/service/service_params.h"

#include "roamer/config/param_table_yaml.h"

namespace roamer::service {

const ParamTable<ServiceParams>& ServiceParamTable() {
  using P = ServiceParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        // 232: the highest domain whose RTPS ports (7400 + 250 * domain + offsets) fit in 16 bits.
        ROAMER_PARAM_REQUIRED(P, domain_id, "domain_id", "", Range::Closed(0, 232), "DDS domain (ROAMER_DOMAIN_ID or --domain override it)"),
        ROAMER_PARAM_REQUIRED(P, health_period_s, "health_period_s", "s", Range::OpenClosed(0, 10), "ServiceHealth heartbeat period on roamer/health"),
        ROAMER_PARAM(P, log_level, "log_level", "", Range::Any(), "lowest level logged"),
        ROAMER_PARAM(P, profiles_file, "profiles_file", "", Range::Any(), "Fast DDS XML profiles (empty: the built-in QoS; --profiles overrides)"),
    };
    AppendNested(&rows, RealtimeParamTable(), "realtime.", "realtime.", [](P& p) -> RealtimeParams& { return p.realtime; });
    return rows;
  }();
  return t;
}

Status ServiceParams::Validate() const {
  if (Status s = CheckRanges(ServiceParamTable(), *this); !s) return s;
  if (const std::string why = realtime.Validate(); !why.empty()) return Status::Error("realtime." + why);
  return Status::Ok();
}

ServiceParams LoadServiceParams(const config::ParamReader& root) {
  ServiceParams p;
  if (!root.Has("service")) return p;
  const config::ParamReader svc = root.Child("service");
  // The realtime rows go through LoadRealtimeParams, which also reads the roles' cpus lists.
  ParamTable<ServiceParams> own;
  for (const auto& row : ServiceParamTable())
    if (row.key.rfind("realtime.", 0) != 0) own.push_back(row);
  config::LoadTable(svc, own, &p);
  p.realtime = LoadRealtimeParams(svc);
  config::ValidateOrFail(svc, p);
  return p;
}

}  // namespace roamer::service
