#include "roamer/config/lidar_yaml.h"

#include "roamer/service/service_params.h"

#include "roamer/config/param_table_yaml.h"
#include "roamer/config/vehicle_yaml.h"

namespace roamer::config {

const ParamTable<LidarBridgeParams>& LidarBridgeParamTable() {
  using P = LidarBridgeParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM(P, wait_for_subscribers_s, "bridge.wait_for_subscribers_s", "s", Range::Closed(0, 600), "replay: wait up to this for a matched reader first"),
        ROAMER_PARAM(P, stop_at_end, "bridge.stop_at_end", "", Range::Any(), "file source: stop the service (exit 0) after the last pose"),
    };
    AppendNested(&rows, lidar::LidarSourceParamTable(), "source.", "source.", [](P& p) -> lidar::LidarSourceParams& { return p.source; });
    AppendNested(&rows, lidar::LidarChainParamTable(), "", "chain.", [](P& p) -> lidar::LidarChainParams& { return p.chain; });
    return rows;
  }();
  return t;
}

Status LidarBridgeParams::Validate() const {
  if (Status s = CheckRanges(LidarBridgeParamTable(), *this); !s) return s;
  if (Status s = source.Validate(); !s) return Status::Error("source." + s.reason);
  if (Status s = chain.Validate(); !s) return s;
  return Status::Ok();
}

LidarBridgeParams LoadLidarBridge(const ParamReader& r, const VehicleParams& vehicle,
                                  const std::string& base_dir) {
  using lidar::LidarSourceType;
  LidarBridgeParams p;
  // The chain's extrinsics and nominal period come from the vehicle file (a file value of
  // covariance.nominal_period_s overrides the period).
  p.chain.T_imu_lidar = vehicle.T_imu_lidar;
  p.chain.nominal_period_s = 1.0 / vehicle.lidar_rate_hz;
  (void)r.Child("source");
  LoadTable(r, LidarBridgeParamTable(), &p);
  p.source.file.path = ResolvePath(base_dir, p.source.file.path);

  // The message's pose is of child_frame_id; the chain's "LiDAR" frame is that frame. The custom
  // pose is a structured value, so not a table row.
  const ParamReader src = r.Child("source");
  lidar::LidarRos2SourceParams& r2 = p.source.ros2;
  if (src.Has("ros2")) {
    Pose3 custom;
    if (r2.child_frame_to_imu == "custom") src.Child("ros2").Get("custom_T_imu_child", &custom);
    if (p.source.type == LidarSourceType::kRos2Odometry) {
      if (r2.child_frame_to_imu == "identity") p.chain.T_imu_lidar = Pose3::Identity();
      if (r2.child_frame_to_imu == "custom") p.chain.T_imu_lidar = custom;
    }
  } else if (p.source.type == LidarSourceType::kRos2Odometry) {
    src.Fail("ros2", "missing (source.type is ros2_odometry)");
  }
  ValidateOrFail(r, p);  // reasons start with their table key
  return p;
}

LidarBridgeParams LoadLidarBridgeFile(const std::string& path, const std::string& vehicle_path) {
  const ParamReader r = ParamReader::FromFile(path);
  const std::string base = DirOf(path);
  const VehicleParams vehicle =
      LoadVehicleFile(vehicle_path.empty() ? base + "/vehicle.yaml" : vehicle_path);
  LidarBridgeParams p = LoadLidarBridge(r, vehicle, base);
  (void)service::LoadServiceParams(r);  // the skeleton's keys, so that Finish() checks the whole file
  r.Finish();
  return p;
}

}  // namespace roamer::config
