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

std::vector<formats::InputEvent> BuildInputs(const InputOptions& o, InputReport* report) {
  auto ds = dataset::OpenDataset(o.dataset_dir);
  if (!ds) throw std::runtime_error(ds.reason);
  const VehicleParams vehicle = config::LoadVehicleFile(ds->vehicle_path());
  std::vector<Timed> events;

  // IMU: candump log → Xsens pipeline (the IMU/CAN reader's decoder and clock mapper).
  {
    const config::ImuCanReaderParams ip = config::LoadImuCanReaderFile(o.imu_config);
    can::XsensImuPipeline pipe(ip.xsens, ip.clock, vehicle.imu);
    std::ifstream in(ds->paths().imu_candump);
    if (!in) throw std::runtime_error(ds->paths().imu_candump + ": cannot open");
    std::string line;
    std::vector<can::ImuOutput> outs;
    while (std::getline(in, line)) {
      can::TimedFrame f;
      if (!can::ParseCandumpLine(line, &f)) {
        ++report->imu_parse_errors;
        continue;
      }
      outs.clear();
      pipe.Push(f, &outs);
      for (const auto& s : outs) events.push_back({s.imu.stamp_ns + kImuArrivalNs, 0, events.size(), s.imu});
    }
    pipe.Flush();
    report->imu_samples = pipe.counters().published;
    if (report->imu_samples == 0)
      throw std::runtime_error("no IMU sample decoded from " + ds->paths().imu_candump + " (clock: " +
                               pipe.clock_reason() + ")");
  }

  // LiDAR: TUM poses → the bridge's chain (extrinsics, covariance, withholding).
  {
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

  // Radar: precomputed log or synthesis + processing (the radar driver's code).
  {
    const std::vector<RadarVelocityMeasurement> radar =
        o.radar_log.empty() ? ComputeRadar(o.dataset_dir, o.radar_config, o.radar_threads) : ReadRadarLog(o.radar_log);
    for (const auto& r : radar) {
      ++report->radar_beams;
      report->radar_valid += r.valid;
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
