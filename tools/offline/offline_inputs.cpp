#include "offline_inputs.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "beam_source.h"
#include "roamer/can/candump.h"
#include "roamer/can/xsens_imu_pipeline.h"
#include "roamer/config/imu_can_yaml.h"
#include "roamer/config/lidar_yaml.h"
#include "roamer/config/radar_yaml.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/core/time.h"
#include "roamer/dataset/dataset.h"
#include "roamer/formats/tum.h"
#include "roamer/radar/beam_processor.h"

namespace roamer::offline {

namespace {
constexpr int64_t kImuArrivalNs = 1'000'000;
constexpr int64_t kRadarArrivalNs = 9'000'000;

struct Timed {
  int64_t arrival_ns;
  int kind;  // 0 IMU, 1 radar, 2 LiDAR (tie order)
  size_t index;
  formats::InputEvent e;
};
}  // namespace

std::vector<RadarVelocityMeasurement> ReadRadarLog(const std::string& path) {
  std::vector<RadarVelocityMeasurement> out;
  for (const auto& e : ReadInputLog(path))
    if (const auto* r = std::get_if<RadarVelocityMeasurement>(&e)) out.push_back(*r);
  return out;
}

std::vector<formats::InputEvent> ReadInputLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open input log");
  std::vector<formats::InputEvent> out;
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    formats::InputEvent e;
    if (auto s = formats::ParseInputEvent(line, &e); !s)
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + s.reason);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<RadarVelocityMeasurement> ComputeRadar(const std::string& dataset_dir, const std::string& radar_config,
                                                   int threads) {
  // Only the processing keys matter here: the source is this dataset.
  const radar::RadarProcessorParams processing =
      config::LoadRadarProcessor(config::ParamReader::FromFile(radar_config).Child("radar"));
  radar::RadarSourceParams sp;
  sp.kind = radar::BeamSourceKind::kSimulation;
  sp.dataset_dir = dataset_dir;
  sp.rate_factor = 0.0;
  auto src = radar_driver::SimBeamSource::Open(sp);
  if (!src) throw std::runtime_error("radar simulation: " + src.reason);
  const uint64_t n = (*src)->beam_count();
  std::vector<RadarVelocityMeasurement> out(n);
  threads = std::max(1, threads);
  auto work = [&](int k) {
    radar::BeamProcessor proc(processing, (*src)->vehicle().radar_waveform);
    RadarBeam beam;
    for (uint64_t i = k; i < n; i += threads) {
      (*src)->SynthesizeBeam(i, &beam);
      out[i] = proc.Process(beam);
      out[i].seq = static_cast<uint32_t>(i);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, k);
  work(0);
  for (auto& t : pool) t.join();
  return out;
}

std::vector<ImuSample> DatasetImu(const dataset::Dataset& ds, const std::string& imu_config, size_t* parse_errors) {
  std::vector<ImuSample> out;
  if (ds.HasFile("imu_samples.log")) {
    for (const auto& e : ReadInputLog(ds.paths().imu_samples)) {
      const auto* s = std::get_if<ImuSample>(&e);
      if (s == nullptr) throw std::runtime_error(ds.paths().imu_samples + ": holds a non-IMU event");
      out.push_back(*s);
    }
    if (out.empty()) throw std::runtime_error(ds.paths().imu_samples + ": no IMU sample");
    return out;
  }
  // candump log → Xsens pipeline (the IMU/CAN reader's decoder and clock mapper).
  const config::ImuCanReaderParams ip = config::LoadImuCanReaderFile(imu_config);
  // The vehicle's IMU spec gives the measurement range: clipped samples are flagged.
  can::XsensImuPipeline pipe(ip.xsens, ip.clock, config::LoadVehicleFile(ds.vehicle_path()).imu);
  std::ifstream in(ds.paths().imu_candump);
  if (!in) throw std::runtime_error(ds.paths().imu_candump + ": cannot open");
  std::string line;
  std::vector<can::ImuOutput> outs;
  while (std::getline(in, line)) {
    can::TimedFrame f;
    if (!can::ParseCandumpLine(line, &f)) {
      ++*parse_errors;
      continue;
    }
    outs.clear();
    pipe.Push(f, &outs);
    for (const auto& s : outs) out.push_back(s.imu);
  }
  pipe.Flush();
  if (out.empty())
    throw std::runtime_error("no IMU sample decoded from " + ds.paths().imu_candump + " (clock: " + pipe.clock_reason() + ")");
  return out;
}

std::vector<RadarPointCloud> DatasetPointClouds(const dataset::Dataset& ds) {
  auto r = radar_driver::LoadDatasetPointClouds(ds.paths().dir);
  if (!r) throw std::runtime_error(r.reason);
  return std::move(*r);
}

std::vector<RadarVelocityMeasurement> PointCloudRadar(const std::vector<RadarPointCloud>& scans,
                                                      const radar::PointCloudEgoVelocityParams& p, InputReport* report) {
  const radar::PointCloudEgoVelocity front(p);
  std::vector<RadarVelocityMeasurement> out;
  for (const RadarPointCloud& c : scans) {
    const radar::EgoVelocityEstimate e = front.Process(c);
    ++report->radar_beams;
    report->radar_points_dropped += e.dropped_non_finite + e.dropped_gate;
    if (e.status == radar::EgoVelocityStatus::kDegenerate) ++report->radar_scans_degenerate;
    if (e.status == radar::EgoVelocityStatus::kNoConsensus || e.status == radar::EgoVelocityStatus::kTooFewPoints)
      ++report->radar_scans_no_consensus;
    if (e.status != radar::EgoVelocityStatus::kOk) continue;
    for (const RadarVelocityMeasurement& r : e.radial) out.push_back(r);
  }
  report->radar_valid = out.size();
  return out;
}

std::vector<formats::InputEvent> BuildInputs(const InputOptions& o, InputReport* report) {
  auto ds = dataset::OpenDataset(o.dataset_dir);
  if (!ds) throw std::runtime_error(ds.reason);
  const VehicleParams vehicle = config::LoadVehicleFile(ds->vehicle_path());
  std::vector<Timed> events;

  // IMU: imu_samples.log, or the candump log through the IMU/CAN reader's Xsens pipeline.
  for (const ImuSample& s : DatasetImu(*ds, o.imu_config, &report->imu_parse_errors))
    events.push_back({s.stamp_ns + kImuArrivalNs, 0, events.size(), s});
  report->imu_samples = events.size();

  // LiDAR: TUM poses → the bridge's chain (extrinsics, covariance, withholding). An imported
  // recording may have none.
  if (!ds->imported() || ds->HasFile("lidar_odometry.tum")) {
    config::LidarBridgeParams lp = config::LoadLidarBridgeFile(o.lidar_config);
    lp.chain.T_imu_lidar = vehicle.T_imu_lidar;
    lp.chain.withhold_enabled = o.lidar_dropout;
    lp.chain.withhold_start_s = o.dropout_start_s;
    lp.chain.withhold_end_s = o.dropout_end_s;
    lidar::LidarOdometryChain chain(lp.chain);
    formats::TumReadReport rep;
    auto poses = formats::ReadTumFile(ds->paths().lidar_tum, &rep);
    if (!poses) throw std::runtime_error(poses.reason);
    report->lidar_latency_s = ds->manifest().lidar_latency_mean_s;
    const int64_t latency_ns = static_cast<int64_t>(report->lidar_latency_s * 1e9);
    for (const auto& p : *poses) {
      lidar::LidarPoseSample s;
      s.stamp_ns = p.stamp_ns;
      s.p_odom_lidar_m = p.pose.p;
      s.q_odom_lidar = Quat(p.pose.R);
      const lidar::ChainStep step = chain.Push(s);
      ++report->lidar_poses;
      if (step.rejected != lidar::PoseRejectReason::kNone) ++report->lidar_rejected;
      if (step.withheld) ++report->lidar_withheld;
      if (step.factor) {
        ++report->lidar_factors;
        events.push_back({step.factor->stamp_ns + latency_ns, 2, events.size(), *step.factor});
      }
    }
    report->lidar_rejected += rep.errors.size();
  }

  // Radar: precomputed log, point clouds through the point-cloud front-end, or beam synthesis +
  // processing (the radar driver's code).
  {
    std::string source = o.radar_source;
    if (source == "auto") source = ds->imported() ? "pointcloud" : "beams";
    if (source != "beams" && source != "pointcloud")
      throw std::runtime_error("radar source '" + o.radar_source + "': use auto, beams or pointcloud");
    if (ds->imported() && source == "beams") throw std::runtime_error("an imported dataset has no EchoDrive beams");
    report->radar_source = source;
    std::vector<RadarVelocityMeasurement> radar;
    if (!o.radar_log.empty()) {
      radar = ReadRadarLog(o.radar_log);
    } else if (source == "pointcloud") {
      if (!ds->imported() || ds->HasFile("radar_points.csv"))
        radar = PointCloudRadar(DatasetPointClouds(*ds), config::LoadPointCloudFrontEndFromDriverFile(o.radar_config),
                                report);
    } else {
      radar = ComputeRadar(o.dataset_dir, o.radar_config, o.radar_threads);
    }
    const bool counted = source == "pointcloud" && o.radar_log.empty();
    for (const auto& r : radar) {
      if (!counted) {
        ++report->radar_beams;
        report->radar_valid += r.valid;
      }
      events.push_back({r.stamp_ns + kRadarArrivalNs, 1, events.size(), r});
    }
  }

  std::stable_sort(events.begin(), events.end(), [](const Timed& a, const Timed& b) {
    if (a.arrival_ns != b.arrival_ns) return a.arrival_ns < b.arrival_ns;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.index < b.index;
  });
  std::vector<formats::InputEvent> out;
  out.reserve(events.size());
  for (auto& t : events) out.push_back(std::move(t.e));
  return out;
}

}  // namespace roamer::offline
