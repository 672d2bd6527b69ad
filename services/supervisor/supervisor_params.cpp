#include "supervisor_params.h"

#include "roamer/config/param_table_yaml.h"
#include "roamer/supervision/param_tables.h"

namespace roamer {

const ParamTable<SupervisorParams>& SupervisorParamTable() {
  using P = SupervisorParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM_REQUIRED(P, publish_period_s, "publish_period_s", "s", Range::OpenClosed(0, 0.1), "SensorStatus period (>= 10 Hz; also published on every change)"),
        ROAMER_PARAM_REQUIRED(P, replay_rate_factor, "replay_rate_factor", "", Range::OpenClosed(0, 1000), "host time to sample time while the IMU is silent: 1 on the vehicle, N for a replay N times faster (bound: 1000)"),
        ROAMER_PARAM_REQUIRED(P, state_backup_period_s, "state_backup_period_s", "s", Range::OpenClosed(0, 60), "roamer/state_backup republish period (bound: 60 s)"),
        ROAMER_PARAM(P, starved_after_s, "starved_after_s", "s", Range::OpenClosed(0, 10), "own loop later than this: the host starves it (silence makes a sensor LATE for 1 s)"),
    };
    using supervision::SensorMonitorParams;
    AppendNested(&rows, supervision::SensorMonitorParamTable(), "lidar.", "lidar.", [](P& p) -> SensorMonitorParams& { return p.lidar; });
    AppendNested(&rows, supervision::SensorMonitorParamTable(), "radar.", "radar.", [](P& p) -> SensorMonitorParams& { return p.radar; });
    AppendNested(&rows, supervision::SensorMonitorParamTable(), "imu.", "imu.", [](P& p) -> SensorMonitorParams& { return p.imu; });
    AppendNested(&rows, supervision::SensorMonitorParamTable(), "state.", "state.", [](P& p) -> SensorMonitorParams& { return p.state; });
    rows.push_back(ROAMER_PARAM_REQUIRED(P, lidar_consistency_enabled, "lidar_consistency.enabled", "", Range::Any(), "check that the LiDAR odometry's speed agrees with the radar's"));
    AppendNested(&rows, supervision::LidarConsistencyParamTable(), "lidar_consistency.", "lidar_consistency.",
                 [](P& p) -> supervision::LidarConsistencyParams& { return p.lidar_consistency; });
    rows.push_back(ROAMER_PARAM_REQUIRED(P, radar_min_valid_fraction, "radar_quality.min_valid_fraction", "", Range::Closed(0, 1), "below this share of valid beams while moving: radar degraded"));
    rows.push_back(ROAMER_PARAM_REQUIRED(P, radar_valid_window_s, "radar_quality.window_s", "s", Range::OpenClosed(0, 600), "window of that share (bound: 600 s)"));
    rows.push_back(ROAMER_PARAM_REQUIRED(P, radar_min_speed_mps, "radar_quality.min_speed_mps", "m/s", Range::Closed(0, 100), "the radar check needs the vehicle this fast (bound: 100 m/s)"));
    AppendNested(&rows, supervision::StampSkewParamTable(), "stamp_skew.", "stamp_skew.",
                 [](P& p) -> supervision::StampSkewParams& { return p.stamp_skew; });
    return rows;
  }();
  return t;
}

SupervisorParams LoadSupervisorParams(const config::ParamReader& cfg) {
  SupervisorParams p;
  const config::ParamReader r = cfg.Child("supervisor");
  config::LoadTable(r, SupervisorParamTable(), &p);
  // The relations inside each map (silent_timeout_s >= timeout_s).
  for (const auto& [key, m] : {std::pair<const char*, const supervision::SensorMonitorParams*>{"lidar", &p.lidar},
                               {"radar", &p.radar}, {"imu", &p.imu}, {"state", &p.state}}) {
    if (Status s = m->Validate(); !s) {
      const size_t colon = s.reason.find(": ");
      r.Child(key).Fail(s.reason.substr(0, colon), s.reason.substr(colon + 2));
    }
  }
  return p;
}

}  // namespace roamer
