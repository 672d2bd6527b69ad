#include "importer.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "roamer/bag/bag_file.h"
#include "roamer/can/candump.h"
#include "roamer/can/xsens.h"
#include "roamer/config/param_reader.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/core/time.h"
#include "roamer/dataset/checksum.h"
#include "roamer/dataset/dataset.h"
#include "roamer/dataset/radar_points.h"
#include "roamer/dataset/truth_velocity.h"
#include "roamer/formats/input_log.h"
#include "roamer/formats/tum.h"

namespace roamer::import {

namespace {

constexpr double kStandardGravity = 9.80665;
constexpr const char* kImportCanIface = "can0";  ///< interface name in the written candump lines

struct Fail {
  std::string why;
};

int Topic(const bag::BagFile& f, const std::string& name, const std::string& what, const std::vector<std::string>& types) {
  const int t = f.FindTopic(name);
  if (t < 0) {
    std::string have;
    for (const auto& bt : f.topics()) have += (have.empty() ? "" : ", ") + bt.name + " (" + bt.type + ")";
    throw Fail{what + " topic '" + name + "' is not in the bag (it has: " + have + ")"};
  }
  const std::string& type = f.topics()[t].type;
  if (std::find(types.begin(), types.end(), type) == types.end()) {
    std::string want;
    for (const auto& x : types) want += (want.empty() ? "" : " or ") + x;
    throw Fail{what + " topic '" + name + "' has type " + type + ", expected " + want};
  }
  return t;
}

int64_t Offset(double s) { return SecondsToNs(s); }

std::string CopyFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw Fail{from + ": cannot open"};
  std::stringstream ss;
  ss << in.rdbuf();
  std::ofstream out(to, std::ios::binary);
  out << ss.str();
  if (!out) throw Fail{to + ": write failed"};
  return ss.str();
}

}  // namespace

Result<ImportReport> RunImport(const ImportOptions& o) {
  using R = Result<ImportReport>;
  ImportReport rep;
  try {
    const ImportMap map = LoadImportMap(o.map_file);
    auto bagr = bag::BagFile::Open(o.bag_file);
    if (!bagr) return R::Error(bagr.reason);
    const bag::BagFile& bag = *bagr;
    rep.format = bag::ToString(bag.format());
    const int t_imu = Topic(bag, map.imu.topic, "imu", {"sensor_msgs/Imu"});
    const int t_lidar = map.lidar.topic.empty()
                            ? -1
                            : Topic(bag, map.lidar.topic, "lidar_odometry", {"nav_msgs/Odometry", "geometry_msgs/PoseStamped"});
    const int t_radar = map.radar.topic.empty() ? -1 : Topic(bag, map.radar.topic, "radar", {"sensor_msgs/PointCloud2"});
    const int t_truth = map.ground_truth.topic.empty()
                            ? -1
                            : Topic(bag, map.ground_truth.topic, "ground_truth", {"geometry_msgs/PoseStamped", "nav_msgs/Odometry"});
    const int t_twist = map.ground_truth.twist_topic.empty()
                            ? -1
                            : Topic(bag, map.ground_truth.twist_topic, "ground_truth.twist", {"geometry_msgs/TwistStamped"});

    std::filesystem::create_directories(o.out_dir);
    const dataset::DatasetPaths paths = dataset::DatasetPaths::In(o.out_dir);
    std::filesystem::remove(paths.manifest);  // an interrupted import leaves no valid dataset

    std::vector<ImuSample> imu;
    std::vector<formats::TumPose> lidar, truth;
    std::vector<int64_t> lidar_latency_ns;
    std::vector<RadarPointCloud> radar;
    std::vector<dataset::TruthVelocityRow> twists;
    std::map<int64_t, Mat3> truth_R;  // stamp → R_world_imu, to put body velocities in the world
    const Mat3 R_flu_frd = Vec3(1.0, -1.0, -1.0).asDiagonal();

    const uint64_t total = bag.messages().size();
    const uint64_t step = std::max<uint64_t>(1, total / 20);
    uint64_t done = 0;
    for (const bag::BagMessage& m : bag.messages()) {
      if (o.progress && ++done % step == 0) o.progress(done, total);
      const int t = static_cast<int>(m.topic);
      if (t != t_imu && t != t_lidar && t != t_radar && t != t_truth && t != t_twist) continue;
      auto v = bag.Decode(m);
      if (!v) throw Fail{v.reason};
      const std::string& type = bag.topics()[t].type;
      const std::string where = "topic " + bag.topics()[t].name + " message " + std::to_string(m.index) + ": ";
      if (t == t_imu) {
        auto r = bag::ReadImu(*v);
        if (!r) throw Fail{where + r.reason};
        ImuSample s;
        s.stamp_ns = (map.imu.use_log_time ? static_cast<int64_t>(m.log_time_ns) : r->stamp_ns) + Offset(map.imu.time_offset_s);
        s.seq = static_cast<uint32_t>(m.index);
        s.gyro_radps = r->angular_velocity * (map.imu.gyro_deg ? M_PI / 180.0 : 1.0);
        s.accel_mps2 = r->linear_acceleration * (map.imu.accel_g ? kStandardGravity : 1.0);
        if (map.imu.axes == ImuAxes::kFrd) {
          s.gyro_radps = R_flu_frd * s.gyro_radps;
          s.accel_mps2 = R_flu_frd * s.accel_mps2;
        }
        if (!s.gyro_radps.allFinite() || !s.accel_mps2.allFinite() || (!imu.empty() && s.stamp_ns <= imu.back().stamp_ns)) {
          ++rep.imu_dropped;
          continue;
        }
        imu.push_back(s);
      } else if (t == t_lidar) {
        auto r = bag::ReadPose(type, *v);
        if (!r) throw Fail{where + r.reason};
        formats::TumPose p;
        p.stamp_ns = r->stamp_ns + Offset(map.lidar.time_offset_s);
        p.pose = r->pose;
        lidar.push_back(p);
        lidar_latency_ns.push_back(static_cast<int64_t>(m.log_time_ns) - r->stamp_ns);
      } else if (t == t_radar) {
        auto r = bag::ReadPointCloud(*v, map.radar.fields);
        if (!r) throw Fail{where + r.reason};
        RadarPointCloud c;
        c.stamp_ns = r->stamp_ns + Offset(map.radar.time_offset_s);
        c.seq = static_cast<uint32_t>(m.index);
        for (const bag::CloudPoint& p : r->points) {
          RadarDetection d;
          d.p_radar_m = Vec3(p.x, p.y, p.z);
          d.radial_speed_mps = map.radar.doppler_sign * p.doppler;
          d.snr_db = p.snr;
          c.points.push_back(d);
        }
        rep.radar_points += c.points.size();
        rep.radar_points_dropped += r->non_finite;
        if (!radar.empty() && c.stamp_ns < radar.back().stamp_ns) throw Fail{where + "scan stamp goes back in time"};
        radar.push_back(std::move(c));
      } else if (t == t_truth) {
        auto r = bag::ReadPose(type, *v);
        if (!r) throw Fail{where + r.reason};
        formats::TumPose p;
        p.stamp_ns = r->stamp_ns + Offset(map.ground_truth.time_offset_s);
        p.pose = r->pose;
        truth.push_back(p);
        truth_R[p.stamp_ns] = p.pose.R;
        if (r->has_twist && t_twist < 0) {
          dataset::TruthVelocityRow row;
          row.stamp_ns = p.stamp_ns;
          row.v_body_mps = r->v_child_mps;
          row.omega_body_radps = r->w_child_radps;
          row.v_world_mps = p.pose.R * r->v_child_mps;
          twists.push_back(row);
        }
      } else if (t == t_twist) {
        auto r = bag::ReadTwist(type, *v);
        if (!r) throw Fail{where + r.reason};
        dataset::TruthVelocityRow row;
        row.stamp_ns = r->stamp_ns + Offset(map.ground_truth.time_offset_s);
        row.v_body_mps = r->linear_mps;
        row.omega_body_radps = r->angular_radps;
        twists.push_back(row);
      }
    }
    if (imu.size() < 2) throw Fail{"imu topic '" + map.imu.topic + "': fewer than 2 usable samples"};
    // Body velocities into the world through the truth pose at the same instant (the nearest
    // within 5 ms); rows without one are dropped and counted.
    if (t_twist >= 0) {
      std::vector<dataset::TruthVelocityRow> kept;
      for (dataset::TruthVelocityRow row : twists) {
        auto it = truth_R.lower_bound(row.stamp_ns - 5'000'000);
        if (it == truth_R.end() || std::abs(it->first - row.stamp_ns) > 5'000'000) {
          auto nx = it;
          if (nx == truth_R.end() || std::abs(nx->first - row.stamp_ns) > 5'000'000) {
            ++rep.truth_twists_unmatched;
            continue;
          }
        }
        auto best = it;
        for (auto nx = it; nx != truth_R.end() && nx->first <= row.stamp_ns + 5'000'000; ++nx)
          if (std::abs(nx->first - row.stamp_ns) < std::abs(best->first - row.stamp_ns)) best = nx;
        row.v_world_mps = best->second * row.v_body_mps;
        kept.push_back(row);
      }
      twists = std::move(kept);
    }

    // ---- files
    dataset::DatasetManifest man;
    man.origin = dataset::kOriginImport;
    man.generator = "roamer_import 0.1.0";
    man.scenario_name = std::filesystem::path(o.bag_file).stem().string();
    man.seed = 0;
    man.t0_ns = imu.front().stamp_ns;
    man.duration_s = NsToSeconds(imu.back().stamp_ns - imu.front().stamp_ns);
    man.imu_rate_hz = (imu.size() - 1) / man.duration_s;
    man.imu_iface = "";
    man.imu_samples = imu.size();
    man.imu_frames = 0;
    rep.imu = imu.size();
    rep.duration_s = man.duration_s;
    std::vector<std::string> files;
    {
      formats::InputLogWriter w;
      if (Status s = w.Open(paths.imu_samples); !s) throw Fail{s.reason};
      for (const ImuSample& s : imu) w.Write(s);
      w.Close();
      files.push_back("imu_samples.log");
    }
    if (t_lidar >= 0) {
      if (Status s = formats::WriteTumFile(paths.lidar_tum, lidar); !s) throw Fail{s.reason};
      files.push_back("lidar_odometry.tum");
      rep.lidar = lidar.size();
      man.lidar_samples = lidar.size();
      if (lidar.size() > 1) man.lidar_rate_hz = (lidar.size() - 1) / NsToSeconds(lidar.back().stamp_ns - lidar.front().stamp_ns);
      // Publication latency = recorder receive time − sample stamp (median), what the offline
      // runner delays LiDAR factors by.
      std::vector<int64_t> lat = lidar_latency_ns;
      std::nth_element(lat.begin(), lat.begin() + lat.size() / 2, lat.end());
      man.lidar_latency_mean_s = lat.empty() ? 0.0 : std::max(0.0, NsToSeconds(lat[lat.size() / 2]));
    }
    if (t_radar >= 0) {
      if (Status s = dataset::WriteRadarPointsFile(paths.radar_points, radar); !s) throw Fail{s.reason};
      files.push_back("radar_points.csv");
      rep.radar_scans = radar.size();
    }
    if (t_truth >= 0) {
      if (Status s = formats::WriteTumFile(paths.truth_tum, truth); !s) throw Fail{s.reason};
      files.push_back("truth.tum");
      rep.truth_poses = truth.size();
      if (!twists.empty()) {
        std::ofstream out(paths.truth_velocity_csv);
        out << dataset::TruthVelocityHeader() << "\n";
        for (const auto& row : twists) out << dataset::FormatTruthVelocityLine(row) << "\n";
        if (!out) throw Fail{paths.truth_velocity_csv + ": write failed"};
        files.push_back("truth_velocity.csv");
        rep.truth_twists = twists.size();
      }
    }
    // vehicle.yaml: the base file with the map's extrinsics.
    {
      const std::string base = map.vehicle.empty() ? o.default_vehicle : map.vehicle;
      YAML::Node v = YAML::LoadFile(base);
      if (!map.T_imu_radar_yaml.empty()) v["extrinsics"]["T_imu_radar"] = YAML::Load(map.T_imu_radar_yaml);
      if (!map.T_imu_lidar_yaml.empty()) v["extrinsics"]["T_imu_lidar"] = YAML::Load(map.T_imu_lidar_yaml);
      std::ofstream out(paths.vehicle_yaml);
      out << "# Written by roamer_import: " << base << " with the extrinsics of " << o.map_file << "\n" << YAML::Dump(v) << "\n";
      out.close();
      (void)config::LoadVehicleFile(paths.vehicle_yaml);  // throws with the key if it is not a valid vehicle
      files.push_back("vehicle.yaml");
    }
    // imu.candump: the same samples as the IMU/CAN reader receives them from an Xsens MTi, so the
    // service replay reads an imported drive like a simulated one. Encoded by the project's Xsens
    // encoder with the LSBs of vehicle.yaml (rounded to the LSB, saturated to int16: 2⁻⁹ rad/s
    // and 2⁻⁸ m/s² by default, ±64 rad/s and ±128 m/s²). SampleTime counts 100 µs ticks from the
    // first sample (the reader maps it onto the receive stamps); every frame of a sample is
    // stamped with the sample's stamp cut to whole µs (candump resolution), i.e. an ideal bus
    // without latency or jitter. imu_samples.log keeps the full-precision values for the offline
    // tools.
    {
      const VehicleParams veh = config::LoadVehicleFile(paths.vehicle_yaml);
      can::XsensCanConfig cfg;
      cfg.accel_lsb_mps2 = veh.imu.accel_lsb_mps2;
      cfg.gyro_lsb_radps = veh.imu.gyro_lsb_radps;
      cfg.output_rate_hz = man.imu_rate_hz;
      if (Status s = cfg.Validate(); !s) throw Fail{"Xsens CAN config from " + paths.vehicle_yaml + ": " + s.reason};
      std::string candump;
      candump.reserve(imu.size() * 5 * 40);
      can::TimedFrame tf;
      tf.iface = kImportCanIface;
      uint64_t frames_n = 0;
      for (size_t i = 0; i < imu.size(); ++i) {
        const ImuSample& s = imu[i];
        can::XsensSample xs;
        const double ticks = std::round(static_cast<double>(s.stamp_ns - imu.front().stamp_ns) * 1e-9 / cfg.sample_time_tick_s);
        xs.sample_time_ticks = static_cast<uint32_t>(static_cast<uint64_t>(ticks) & 0xFFFFFFFFull);
        xs.group_counter = static_cast<uint16_t>(i & 0xFFFF);
        xs.status = s.status;
        xs.accel_mps2 = s.accel_mps2;
        xs.gyro_radps = s.gyro_radps;
        tf.stamp_ns = (s.stamp_ns / 1000) * 1000;
        for (const can::CanFrame& f : can::EncodeXsensSample(xs, cfg)) {
          tf.frame = f;
          candump += can::FormatCandumpLine(tf);
          candump += '\n';
          ++frames_n;
        }
      }
      std::ofstream out(paths.imu_candump, std::ios::binary);
      out << candump;
      out.close();
      if (!out) throw Fail{paths.imu_candump + ": write failed"};
      files.push_back("imu.candump");
      man.imu_iface = kImportCanIface;
      man.imu_frames = frames_n;
    }
    CopyFile(o.map_file, paths.import_map);
    files.push_back("import_map.yaml");

    const auto src = dataset::DigestFile(o.bag_file);
    if (!src) throw Fail{src.reason};
    man.import_info = {
        {"source_file", std::filesystem::absolute(o.bag_file).string()},
        {"source_format", rep.format},
        {"source_size_bytes", std::to_string(src->size_bytes)},
        {"source_fnv1a64", dataset::FormatHex64(src->fnv1a64)},
        {"map_file", "import_map.yaml"},
        {"imu_topic", map.imu.topic},
        {"lidar_odometry_topic", map.lidar.topic},
        {"radar_topic", map.radar.topic},
        {"ground_truth_topic", map.ground_truth.topic},
        {"ground_truth_twist_topic", map.ground_truth.twist_topic},
    };
    for (const auto& [k, n] : bag.compressions()) man.import_info.emplace_back("chunks_" + k, std::to_string(n));
    man.stats = {{"imu_samples", static_cast<double>(rep.imu)},
                 {"imu_dropped", static_cast<double>(rep.imu_dropped)},
                 {"lidar_poses", static_cast<double>(rep.lidar)},
                 {"radar_scans", static_cast<double>(rep.radar_scans)},
                 {"radar_points", static_cast<double>(rep.radar_points)},
                 {"radar_points_dropped_non_finite", static_cast<double>(rep.radar_points_dropped)},
                 {"truth_poses", static_cast<double>(rep.truth_poses)},
                 {"truth_twists", static_cast<double>(rep.truth_twists)},
                 {"truth_twists_unmatched", static_cast<double>(rep.truth_twists_unmatched)}};
    for (const std::string& f : files) {
      const auto d = dataset::DigestFile(o.out_dir + "/" + f);
      if (!d) throw Fail{d.reason};
      man.files.push_back({f, d->size_bytes, d->fnv1a64});
    }
    std::ofstream mo(paths.manifest);
    mo << dataset::FormatManifest(man);
    mo.close();
    if (!mo) throw Fail{paths.manifest + ": write failed"};
    auto check = dataset::OpenDataset(o.out_dir);
    if (!check) throw Fail{"written dataset does not verify: " + check.reason};
  } catch (const Fail& f) {
    return R::Error(f.why);
  } catch (const std::exception& e) {
    return R::Error(e.what());
  }
  return R::Ok(rep);
}

}  // namespace roamer::import
