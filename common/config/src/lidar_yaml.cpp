#include "roamer/config/lidar_yaml.h"
#include "roamer/service/service_params.h"

#include "roamer/config/param_table_yaml.h"
#include "roamer/config/vehicle_yaml.h"

namespace roamer::config {

Status LidarBridgeParams::Validate() const {
  if (Status s = source.Validate(); !s) return Status::Error("source." + s.reason);
  if (Status s = chain.Validate(); !s) return s;
  return Status::Ok();
}

LidarBridgeParams LoadLidarBridge(const ParamReader& r, const VehicleParams& vehicle,
                                  const std::string& base_dir) {
  using lidar::LidarSourceType;
  using lidar::ReplayMode;
  LidarBridgeParams p;
  if (r.Has("bridge")) {
    const ParamReader b = r.Child("bridge");
    b.GetOr("wait_for_subscribers_s", &p.wait_for_subscribers_s);
    b.GetOr("stop_at_end", &p.stop_at_end);
    if (!(p.wait_for_subscribers_s >= 0.0 && p.wait_for_subscribers_s <= 600.0))
      b.Fail("wait_for_subscribers_s", "must be in [0, 600]");
  }

  const ParamReader src = r.Child("source");
  std::string type;
  src.Get("type", &type);
  if (type == "tum_file") {
    p.source.type = LidarSourceType::kTumFile;
  } else if (type == "udp") {
    p.source.type = LidarSourceType::kUdp;
  } else if (type == "ros2_odometry") {
    p.source.type = LidarSourceType::kRos2Odometry;
  } else {
    src.Fail("type", "expected 'tum_file', 'udp' or 'ros2_odometry', got '" + type + "'");
  }
  // Both sub-maps are read whatever the type so that a typo in the unused one is still caught.
  if (src.Has("file")) {
    const ParamReader f = src.Child("file");
    f.GetOr("path", &p.source.file.path);
    p.source.file.path = ResolvePath(base_dir, p.source.file.path);
    std::string mode = "realtime";
    f.GetOr("mode", &mode);
    if (mode == "realtime") {
      p.source.file.mode = ReplayMode::kRealTime;
    } else if (mode == "rate") {
      p.source.file.mode = ReplayMode::kRate;
    } else if (mode == "as_fast_as_possible") {
      p.source.file.mode = ReplayMode::kAsFastAsPossible;
    } else {
      f.Fail("mode", "expected 'realtime', 'rate' or 'as_fast_as_possible', got '" + mode + "'");
    }
    f.GetOr("rate_factor", &p.source.file.rate_factor);
    f.GetOr("start_offset_s", &p.source.file.start_offset_s);
    f.GetOr("output_latency_s", &p.source.file.output_latency_s);
    f.GetOr("start_at_unix_s", &p.source.file.start_at_unix_s);
    f.GetOr("quat_unit_tol", &p.source.file.quat_unit_tol);
  }
  if (src.Has("udp")) {
    const ParamReader u = src.Child("udp");
    u.GetOr("bind_address", &p.source.udp.bind_address);
    u.GetOr("port", &p.source.udp.port);
    u.GetOr("receive_buffer_bytes", &p.source.udp.receive_buffer_bytes);
  }

  lidar::LidarChainParams& c = p.chain;
  c.T_imu_lidar = vehicle.T_imu_lidar;
  if (src.Has("ros2")) {
    const ParamReader ros = src.Child("ros2");
    lidar::LidarRos2SourceParams& r2 = p.source.ros2;
    ros.GetOr("topic", &r2.topic);
    ros.GetOr("child_frame_to_imu", &r2.child_frame_to_imu);
    ros.GetOr("frame_id", &r2.frame_id);
    ros.GetOr("child_frame_id", &r2.child_frame_id);
    ros.GetOr("queue_depth", &r2.queue_depth);
    // The message's pose is of child_frame_id; the chain's "LiDAR" frame is that frame.
    Pose3 custom;
    if (r2.child_frame_to_imu == "custom") ros.Get("custom_T_imu_child", &custom);
    if (p.source.type == LidarSourceType::kRos2Odometry) {
      if (r2.child_frame_to_imu == "identity") c.T_imu_lidar = Pose3::Identity();
      if (r2.child_frame_to_imu == "custom") c.T_imu_lidar = custom;
    }
  } else if (p.source.type == LidarSourceType::kRos2Odometry) {
    src.Fail("ros2", "missing (source.type is ros2_odometry)");
  }
  c.nominal_period_s = 1.0 / vehicle.lidar_rate_hz;
  LoadTable(r, lidar::LidarChainParamTable(), &c);

  if (Status s = p.source.Validate(); !s) {
    // The source's reasons start with its field path ("file.rate_factor: ..."), under source.
    const size_t colon = s.reason.find(": ");
    if (colon == std::string::npos) src.Fail("", s.reason);
    src.Fail(s.reason.substr(0, colon), s.reason.substr(colon + 2));
  }
  ValidateOrFail(r, c);  // the chain's reasons start with their table key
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
