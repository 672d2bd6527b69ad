#include "roamer/dataset/writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "roamer/can/candump.h"
#include "roamer/can/xsens.h"
#include "roamer/dataset/checksum.h"
#include "roamer/dataset/dataset.h"
#include "roamer/dataset/truth_velocity.h"
#include "roamer/formats/tum.h"
#include "roamer/sim/imu_model.h"
#include "roamer/sim/lidar_odometry_model.h"

namespace roamer::dataset {
namespace {

Status WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::Error(path + ": cannot open for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

Status CopyFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) return Status::Error(from + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return WriteText(to, ss.str());
}

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

Status ApplyRadarSceneOverrides(const std::map<std::string, double>& o, sim::RadarSimParams* p) {
  for (const auto& [k, v] : o) {
    if (k == "rock_density_per_m2") p->rock.density_per_m2 = v;
    else if (k == "bush_density_per_m2") p->bush.density_per_m2 = v;
    else if (k == "tree_density_per_m2") p->tree.density_per_m2 = v;
    else if (k == "post_spacing_m") p->post_spacing_m = v;
    else if (k == "movers_per_minute") p->movers_per_minute = v;
    else if (k == "object_corridor_m") p->object_corridor_m = v;
    else if (k == "trail_clear_half_width_m") p->trail_clear_half_width_m = v;
    else if (k == "interference_probability") p->interference_probability = v;
    else
      return Status::Error("radar_scene." + k +
                           ": unknown (known: rock/bush/tree_density_per_m2, post_spacing_m, movers_per_minute, "
                           "object_corridor_m, trail_clear_half_width_m, interference_probability)");
  }
  if (Status s = p->Validate(); !s) return Status::Error("radar_scene: " + s.reason);
  return Status::Ok();
}

Result<DatasetWriteReport> WriteDataset(const sim::ScenarioParams& sc, const VehicleParams& vehicle,
                                        const DatasetWriteOptions& opt) {
  using R = Result<DatasetWriteReport>;
  namespace fs = std::filesystem;
  if (opt.out_dir.empty()) return R::Error("no output folder given");
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) return R::Error(opt.out_dir + ": cannot create folder: " + ec.message());
  const DatasetPaths paths = DatasetPaths::In(opt.out_dir);
  fs::remove(paths.manifest, ec);  // an old manifest must never describe new files

  Result<sim::Drive> drive = sim::Drive::Build(sc, vehicle, opt.seed);
  if (!drive) return R::Error(drive.reason);
  sim::RadarSimParams radar_params;
  if (Status s = ApplyRadarSceneOverrides(sc.radar_scene, &radar_params); !s) return R::Error(s.reason);

  DatasetWriteReport rep;
  rep.stats = drive->Stats();
  DatasetManifest m;
  m.generator = opt.generator;
  m.scenario_name = sc.name;
  m.seed = opt.seed;
  m.t0_ns = drive->t0_ns();
  m.duration_s = drive->duration_s();

  // IMU → CAN log, truth at the IMU sample instants.
  {
    const sim::ImuModel imu(*drive, vehicle.imu, sc.imu, opt.seed);
    const std::vector<sim::ImuModelSample> samples = imu.Generate();
    can::XsensCanConfig cfg;
    cfg.accel_lsb_mps2 = vehicle.imu.accel_lsb_mps2;
    cfg.gyro_lsb_radps = vehicle.imu.gyro_lsb_radps;
    cfg.output_rate_hz = vehicle.imu.rate_hz;
    if (Status s = cfg.Validate(); !s) return R::Error("Xsens CAN config: " + s.reason);
    sim::CanReceiveModel bus(sc.imu, opt.seed);
    std::string candump, truth_csv;
    candump.reserve(samples.size() * 5 * 40);
    truth_csv.reserve(samples.size() * 130);
    truth_csv += TruthVelocityHeader();
    truth_csv += '\n';
    std::vector<formats::TumPose> truth_poses;
    truth_poses.reserve(samples.size());
    can::TimedFrame tf;
    tf.iface = opt.can_iface;
    std::vector<int> lens;
    for (const sim::ImuModelSample& s : samples) {
      can::XsensSample xs;
      xs.sample_time_ticks = s.sample_time_ticks;
      xs.group_counter = s.group_counter;
      xs.status = s.status;
      xs.accel_mps2 = s.accel_mps2;
      xs.gyro_radps = s.gyro_radps;
      const std::vector<can::CanFrame> frames = can::EncodeXsensSample(xs, cfg);
      lens.clear();
      for (const can::CanFrame& f : frames) lens.push_back(f.len);
      const std::vector<int64_t> stamps = bus.Stamp(s.stamp_true_ns, lens, cfg.extended_id);
      for (size_t i = 0; i < frames.size(); ++i) {
        tf.stamp_ns = stamps[i];
        tf.frame = frames[i];
        candump += can::FormatCandumpLine(tf);
        candump += '\n';
      }
      rep.can_frames += frames.size();
      const sim::TruthState ts = drive->truth().At(s.t_s);
      truth_poses.push_back({s.stamp_true_ns, ts.T_world_imu});
      TruthVelocityRow row;
      row.stamp_ns = s.stamp_true_ns;
      row.v_world_mps = ts.v_world_mps;
      row.v_body_mps = ts.v_imu_mps();
      row.omega_body_radps = ts.omega_imu_radps;
      truth_csv += FormatTruthVelocityLine(row);
      truth_csv += '\n';
    }
    rep.imu_samples = samples.size();
    if (Status s = WriteText(paths.imu_candump, candump); !s) return R::Error(s.reason);
    if (Status s = WriteText(paths.truth_velocity_csv, truth_csv); !s) return R::Error(s.reason);
    if (Status s = formats::WriteTumFile(paths.truth_tum, truth_poses); !s) return R::Error(s.reason);
    m.imu_rate_hz = vehicle.imu.rate_hz;
    m.imu_iface = opt.can_iface;
    m.imu_samples = rep.imu_samples;
    m.imu_frames = rep.can_frames;
  }

  // LiDAR odometry.
  {
    const sim::LidarOdometryModel lio(*drive, vehicle.T_imu_lidar, vehicle.lidar_rate_hz, sc.lidar, opt.seed);
    const std::vector<sim::LidarOdometrySample> samples = lio.Generate();
    std::vector<formats::TumPose> poses;
    poses.reserve(samples.size());
    for (const sim::LidarOdometrySample& s : samples) {
      poses.push_back({s.stamp_ns, s.T_odom_lidar});
      if (s.outlier) {
        m.lidar_outlier_t_s.push_back(s.t_s);
        ++rep.lidar_outliers;
      }
    }
    if (Status s = formats::WriteTumFile(paths.lidar_tum, poses); !s) return R::Error(s.reason);
    rep.lidar_samples = samples.size();
    m.lidar_rate_hz = vehicle.lidar_rate_hz;
    m.lidar_latency_mean_s = sc.lidar.latency_mean_s;
    m.lidar_latency_jitter_s = sc.lidar.latency_jitter_s;
    m.lidar_samples = rep.lidar_samples;
    for (const sim::LidarDegradation& d : sc.lidar.degradations)
      m.lidar_degradations.push_back(d.name + " " + sim::ToString(d.kind) + " " + Num(d.t_start_s) + " " +
                                     Num(d.t_end_s));
  }

  // Radar scene: generated from the drive's terrain and route with the run seed.
  {
    const sim::RadarScene scene =
        sim::RadarScene::Generate(drive->terrain(), drive->route_polyline(), radar_params, opt.seed);
    if (Status s = scene.Write(paths.radar_scene_bin); !s) return R::Error(s.reason);
    rep.radar_static_reflectors = scene.reflectors().size();
    rep.radar_moving_reflectors = scene.movers().size();
    std::ostringstream y;
    y << "# Radar scene of this dataset. Beams are synthesised on demand from the scene file, the\n"
      << "# drive (rebuilt from scenario.yaml + vehicle.yaml + seed) and the radar model defaults\n"
      << "# (roamer/sim/radar_scene.h RadarSimParams) with the overrides below.\n";
    y << "seed: " << opt.seed << "\n";
    y << "scene_file: radar_scene.bin\n";
    y << "static_reflectors: " << rep.radar_static_reflectors << "\n";
    y << "moving_reflectors: " << rep.radar_moving_reflectors << "\n";
    y << "scene_overrides:" << (sc.radar_scene.empty() ? " {}" : "") << "\n";
    for (const auto& [k, v] : sc.radar_scene) y << "  " << k << ": " << Num(v) << "\n";
    if (Status s = WriteText(paths.radar_yaml, y.str()); !s) return R::Error(s.reason);
  }

  if (Status s = CopyFile(opt.scenario_file, paths.scenario_yaml); !s) return R::Error(s.reason);
  if (Status s = CopyFile(opt.vehicle_file, paths.vehicle_yaml); !s) return R::Error(s.reason);

  if (const sim::CalibrationError& c = sc.calibration_error; c.Any()) {
    m.calibration_truth = {{"radar_roll_deg", c.radar_rpy_deg.x()},
                           {"radar_pitch_deg", c.radar_rpy_deg.y()},
                           {"radar_yaw_deg", c.radar_rpy_deg.z()},
                           {"radar_time_offset_s", c.radar_time_offset_s},
                           {"radar_time_drift_s_per_s", c.radar_time_drift_s_per_s},
                           {"lidar_time_offset_s", c.lidar_time_offset_s},
                           {"lidar_time_drift_s_per_s", c.lidar_time_drift_s_per_s}};
  }
  const sim::DriveStats& st = rep.stats;
  m.stats = {{"distance_m", st.distance_m},
             {"top_speed_mps", st.top_speed_mps},
             {"duration_s", st.duration_s},
             {"rest_share", st.rest_share},
             {"max_lat_accel_mps2", st.max_lat_accel_mps2},
             {"rms_vert_accel_mps2", st.rms_vert_accel_mps2},
             {"max_abs_roll_deg", st.max_abs_roll_rad * 180.0 / M_PI},
             {"max_abs_pitch_deg", st.max_abs_pitch_rad * 180.0 / M_PI},
             {"height_range_m", st.max_height_m - st.min_height_m},
             {"ride_height_min_m", st.ride_height_min_m},
             {"ride_height_max_m", st.ride_height_max_m},
             {"end_to_start_m", st.end_to_start_m}};
  for (const std::string& name : {std::string("imu.candump"), std::string("lidar_odometry.tum"),
                                  std::string("truth.tum"), std::string("truth_velocity.csv"),
                                  std::string("scenario.yaml"), std::string("vehicle.yaml"),
                                  std::string("radar.yaml"), std::string("radar_scene.bin")}) {
    const Result<FileDigest> d = DigestFile(paths.dir + "/" + name);
    if (!d) return R::Error(d.reason);
    m.files.push_back({name, d->size_bytes, d->fnv1a64});
  }
  if (Status s = WriteText(paths.manifest, FormatManifest(m)); !s) return R::Error(s.reason);
  return R::Ok(rep);
}

}  // namespace roamer::dataset
