#include "import_map.h"

#include <yaml-cpp/yaml.h>

#include "roamer/config/param_reader.h"

namespace roamer::import {

namespace {
double Offset(const config::ParamReader& r) {
  double v = 0.0;
  r.GetOr("time_offset_s", &v);
  return v;
}
std::string FlowText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}
}  // namespace

ImportMap LoadImportMap(const std::string& path) {
  const config::ParamReader r = config::ParamReader::FromFile(path);
  const YAML::Node raw = YAML::LoadFile(path);
  ImportMap m;
  {
    const config::ParamReader imu = r.Child("imu");
    imu.Get("topic", &m.imu.topic);
    std::string gyro = "rad/s", accel = "m/s^2", axes = "flu", stamp = "header";
    imu.GetOr("gyro_unit", &gyro);
    imu.GetOr("accel_unit", &accel);
    imu.GetOr("axes", &axes);
    imu.GetOr("stamp", &stamp);
    if (gyro != "rad/s" && gyro != "deg/s") imu.Fail("gyro_unit", "expected rad/s or deg/s, got '" + gyro + "'");
    if (accel != "m/s^2" && accel != "g") imu.Fail("accel_unit", "expected m/s^2 or g, got '" + accel + "'");
    if (axes != "flu" && axes != "frd") imu.Fail("axes", "expected flu or frd, got '" + axes + "'");
    if (stamp != "header" && stamp != "log") imu.Fail("stamp", "expected header or log, got '" + stamp + "'");
    m.imu.gyro_deg = gyro == "deg/s";
    m.imu.accel_g = accel == "g";
    m.imu.axes = axes == "frd" ? ImuAxes::kFrd : ImuAxes::kFlu;
    m.imu.use_log_time = stamp == "log";
    m.imu.time_offset_s = Offset(imu);
  }
  if (r.Has("lidar_odometry")) {
    const config::ParamReader l = r.Child("lidar_odometry");
    l.Get("topic", &m.lidar.topic);
    l.Get("T_imu_lidar", &m.lidar.T_imu_lidar);
    m.T_imu_lidar_yaml = FlowText(raw["lidar_odometry"]["T_imu_lidar"]);
    m.lidar.time_offset_s = Offset(l);
  }
  if (r.Has("radar")) {
    const config::ParamReader rd = r.Child("radar");
    rd.Get("topic", &m.radar.topic);
    rd.Get("kind", &m.radar.kind);
    if (m.radar.kind != "pointcloud")
      rd.Fail("kind", "only 'pointcloud' (sensor_msgs/PointCloud2 with a Doppler field) is supported, got '" + m.radar.kind + "'");
    const config::ParamReader f = rd.Child("fields");
    f.Get("x", &m.radar.fields.x);
    f.Get("y", &m.radar.fields.y);
    f.Get("z", &m.radar.fields.z);
    f.Get("doppler", &m.radar.fields.doppler);
    m.radar.fields.snr.clear();
    f.GetOr("snr", &m.radar.fields.snr);
    rd.GetOr("doppler_sign", &m.radar.doppler_sign);
    if (m.radar.doppler_sign != 1.0 && m.radar.doppler_sign != -1.0) rd.Fail("doppler_sign", "expected 1 or -1");
    rd.Get("T_imu_radar", &m.radar.T_imu_radar);
    m.T_imu_radar_yaml = FlowText(raw["radar"]["T_imu_radar"]);
    m.radar.time_offset_s = Offset(rd);
  }
  if (r.Has("ground_truth")) {
    const config::ParamReader g = r.Child("ground_truth");
    g.Get("topic", &m.ground_truth.topic);
    g.GetOr("twist_topic", &m.ground_truth.twist_topic);
    m.ground_truth.time_offset_s = Offset(g);
  }
  r.GetOr("vehicle", &m.vehicle);
  r.Finish();
  return m;
}

}  // namespace roamer::import
