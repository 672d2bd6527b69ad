#include "exporter.h"

#include <filesystem>

#include "offline_inputs.h"
#include "roamer/bag/ros_types.h"
#include "roamer/core/time.h"
#include "roamer/dataset/dataset.h"
#include "roamer/dataset/truth_velocity.h"
#include "roamer/formats/tum.h"

namespace roamer::bag_export {

namespace {
constexpr int64_t kImuLogDelayNs = 1'000'000;
constexpr int64_t kRadarLogDelayNs = 9'000'000;
}  // namespace

Result<ExportReport> ExportDataset(const ExportOptions& o) {
  using R = Result<ExportReport>;
  auto ds = dataset::OpenDataset(o.dataset_dir);
  if (!ds) return R::Error(ds.reason);
  ExportReport rep;
  try {
    size_t parse_errors = 0;
    const std::vector<ImuSample> imu = offline::DatasetImu(*ds, o.imu_config, &parse_errors);
    const std::vector<RadarPointCloud> clouds = offline::DatasetPointClouds(*ds);
    bag::BagWriter::Options wo;
    wo.format = o.format;
    wo.compression = o.compression;
    auto w = bag::BagWriter::Open(o.out_file, wo);
    if (!w) return R::Error(w.reason);
    bag::BagWriter& bw = **w;
    const bag::Dialect d = bw.dialect();
    auto t_imu = bw.AddTopic("/imu", "sensor_msgs/Imu");
    auto t_lidar = bw.AddTopic("/lidar/odometry", "nav_msgs/Odometry");
    auto t_radar = bw.AddTopic("/radar/points", "sensor_msgs/PointCloud2");
    auto t_pose = bw.AddTopic("/ground_truth/pose", "geometry_msgs/PoseStamped");
    auto t_twist = bw.AddTopic("/ground_truth/twist", "geometry_msgs/TwistStamped");
    for (const auto* t : {&t_imu, &t_lidar, &t_radar, &t_pose, &t_twist})
      if (!*t) return R::Error(t->reason);

    // Messages go out in log-time order, as a recorder writes them: merge the streams.
    struct Out {
      uint64_t log_ns;
      int kind;
      size_t index;
    };
    std::vector<Out> order;
    for (size_t i = 0; i < imu.size(); ++i) order.push_back({static_cast<uint64_t>(imu[i].stamp_ns + kImuLogDelayNs), 0, i});
    formats::TumReadReport tr;
    auto lidar = formats::ReadTumFile(ds->paths().lidar_tum, &tr);
    if (!lidar) return R::Error(lidar.reason);
    const int64_t lidar_latency_ns = SecondsToNs(ds->manifest().lidar_latency_mean_s);
    for (size_t i = 0; i < lidar->size(); ++i)
      order.push_back({static_cast<uint64_t>((*lidar)[i].stamp_ns + lidar_latency_ns), 1, i});
    for (size_t i = 0; i < clouds.size(); ++i)
      order.push_back({static_cast<uint64_t>(clouds[i].stamp_ns + kRadarLogDelayNs), 2, i});
    auto truth = formats::ReadTumFile(ds->paths().truth_tum, &tr);
    if (!truth) return R::Error(truth.reason);
    for (size_t i = 0; i < truth->size(); ++i) order.push_back({static_cast<uint64_t>((*truth)[i].stamp_ns), 3, i});
    auto vel = dataset::ReadTruthVelocityFile(ds->paths().truth_velocity_csv);
    if (!vel) return R::Error(vel.reason);
    for (size_t i = 0; i < vel->size(); ++i) order.push_back({static_cast<uint64_t>((*vel)[i].stamp_ns), 4, i});
    std::stable_sort(order.begin(), order.end(), [](const Out& a, const Out& b) {
      return a.log_ns != b.log_ns ? a.log_ns < b.log_ns : a.kind < b.kind;
    });

    bag::PointFieldNames names;
    names.doppler = "velocity";
    names.snr = "intensity";
    for (const Out& e : order) {
      Status s;
      const uint32_t seq = static_cast<uint32_t>(e.index);
      if (e.kind == 0) {
        bag::ImuReading r;
        r.stamp_ns = imu[e.index].stamp_ns;
        r.frame_id = "imu";
        r.angular_velocity = imu[e.index].gyro_radps;
        r.linear_acceleration = imu[e.index].accel_mps2;
        s = bw.Write(*t_imu, e.log_ns, bag::MakeImu(d, r, seq));
        ++rep.imu;
      } else if (e.kind == 1) {
        bag::PoseReading r;
        r.stamp_ns = (*lidar)[e.index].stamp_ns;
        r.frame_id = "odom";
        r.child_frame_id = "lidar";
        r.pose = (*lidar)[e.index].pose;
        s = bw.Write(*t_lidar, e.log_ns, bag::MakeOdometry(d, r, seq));
        ++rep.lidar;
      } else if (e.kind == 2) {
        const RadarPointCloud& c = clouds[e.index];
        std::vector<bag::CloudPoint> pts;
        pts.reserve(c.points.size());
        for (const RadarDetection& p : c.points)
          pts.push_back({p.p_radar_m.x(), p.p_radar_m.y(), p.p_radar_m.z(), p.radial_speed_mps, p.snr_db});
        s = bw.Write(*t_radar, e.log_ns, bag::MakePointCloud(d, c.stamp_ns, "radar", c.seq, pts, names));
        ++rep.radar_scans;
        rep.radar_points += pts.size();
      } else if (e.kind == 3) {
        bag::PoseReading r;
        r.stamp_ns = (*truth)[e.index].stamp_ns;
        r.frame_id = "world";
        r.pose = (*truth)[e.index].pose;
        s = bw.Write(*t_pose, e.log_ns, bag::MakePoseStamped(d, r, seq));
        ++rep.truth_poses;
      } else {
        bag::TwistReading r;
        r.stamp_ns = (*vel)[e.index].stamp_ns;
        r.frame_id = "imu";
        r.linear_mps = (*vel)[e.index].v_body_mps;
        r.angular_radps = (*vel)[e.index].omega_body_radps;
        s = bw.Write(*t_twist, e.log_ns, bag::MakeTwistStamped(d, r, seq));
        ++rep.truth_twists;
      }
      if (!s) return R::Error(o.out_file + ": " + s.reason);
    }
    if (Status s = bw.Close(); !s) return R::Error(o.out_file + ": " + s.reason);
  } catch (const std::exception& e) {
    return R::Error(e.what());
  }
  rep.bytes = std::filesystem::file_size(o.out_file);
  return R::Ok(rep);
}

}  // namespace roamer::bag_export
