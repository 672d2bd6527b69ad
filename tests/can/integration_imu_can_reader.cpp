// GIVEN the simulated default drive (fixture dataset_default_s1) WHEN the real
// roamer_imu_can_reader process replays 30 s of its CAN log (5× real time) on a private DDS
// domain THEN a subscriber here receives every complete sample group of that stretch exactly
// once, in order, at the sensor rate, with values equal to the simulator's measurements within
// half an LSB (the CAN quantisation) and stamps on the simulator's true sample instants up to a
// constant latency. The simulator's samples are regenerated from the dataset's seed (the model is
// deterministic) and checked against the dataset's truth stamps first.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "roamer/can/candump.h"
#include "roamer/config/scenario_yaml.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/dataset/dataset.h"
#include "roamer/formats/tum.h"
#include "roamer/sim/drive.h"
#include "roamer/sim/imu_model.h"
#include "roamer/testing/child_process.h"
#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/ImuPubSubTypes.h"

namespace roamer {
namespace {

const std::string kDataset = std::string(ROAMER_BINARY_DIR) + "/datasets/default_s1";
constexpr double kStretchS = 30.0;
constexpr double kRate = 5.0;

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

/// Complete sample groups in the first `stretch_s` of the log, counted straight from its lines:
/// a SampleTime opens a group; complete = all five Xsens ids seen before the next SampleTime.
std::vector<uint32_t> CompleteGroupTicks(const std::string& path, double stretch_s) {
  std::ifstream in(path);
  std::string line;
  std::vector<uint32_t> ticks;
  std::set<uint32_t> ids;
  uint32_t open_ticks = 0;
  bool open = false;
  int64_t first_ns = -1;
  auto close = [&] {
    if (open && ids.size() == 5) ticks.push_back(open_ticks);
    ids.clear();
  };
  while (std::getline(in, line)) {
    can::TimedFrame f;
    if (!can::ParseCandumpLine(line, &f).ok) continue;
    if (first_ns < 0) first_ns = f.stamp_ns;
    if (f.stamp_ns >= first_ns + static_cast<int64_t>(stretch_s * 1e9)) break;
    if (f.frame.id == 0x005 && f.frame.len == 4) {
      close();
      open = true;
      open_ticks = (uint32_t{f.frame.data[0]} << 24) | (uint32_t{f.frame.data[1]} << 16) |
                   (uint32_t{f.frame.data[2]} << 8) | f.frame.data[3];
    }
    if (open) ids.insert(f.frame.id);
  }
  close();
  return ticks;
}

TEST(ImuCanReaderIntegration, ReplayedCanLogMatchesTheSimulatorWithinQuantisation) {
  // The simulator's samples, regenerated from the dataset's own scenario, vehicle and seed.
  auto ds = dataset::OpenDataset(kDataset);
  ASSERT_TRUE(ds) << ds.reason << " (fixture dataset_default_s1 missing?)";
  const sim::ScenarioParams sc = config::LoadScenarioFile(ds->scenario_path());
  const VehicleParams vehicle = config::LoadVehicleFile(ds->vehicle_path());
  auto drive = sim::Drive::Build(sc, vehicle, ds->seed());
  ASSERT_TRUE(drive) << drive.reason;
  const std::vector<sim::ImuModelSample> samples =
      sim::ImuModel(*drive, vehicle.imu, sc.imu, ds->seed()).Generate();
  auto truth = formats::ReadTumFile(ds->paths().truth_tum);
  ASSERT_TRUE(truth) << truth.reason;
  ASSERT_EQ(truth->size(), samples.size());
  for (size_t i = 0; i < samples.size(); i += 997) {
    // truth.tum carries seconds as text with limited precision: equal to within 1 µs.
    ASSERT_NEAR(static_cast<double>((*truth)[i].stamp_ns - samples[i].stamp_true_ns), 0.0, 1000.0)
        << "regeneration differs at " << i;
  }
  std::map<uint32_t, size_t> by_ticks;
  for (size_t i = 0; i < samples.size(); ++i) by_ticks[samples[i].sample_time_ticks] = i;
  const std::vector<uint32_t> expected = CompleteGroupTicks(ds->paths().imu_candump, kStretchS);
  ASSERT_GT(expected.size(), static_cast<size_t>(kStretchS * 390));

  const int domain = test::TestDomainId(61);
  ::setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  // Every sample must arrive: KEEP_ALL histories (see ProfilesWithKeepAll).
  const std::string profiles = test::ProfilesWithKeepAll(
      std::string(ROAMER_BINARY_DIR) + "/test_imu_can_reader_profiles.xml", {"imu_writer", "imu_reader"},
      /*transient_local=*/true);
  ::setenv("ROAMER_PROFILES", profiles.c_str(), 1);
  std::mutex mu;
  std::vector<msg::Imu> got;
  transport::ParticipantOptions po;
  po.name = "test_imu_subscriber";
  auto participant = transport::Participant::Create(po);
  auto reader = participant->CreateReader<msg::ImuPubSubType>(
      transport::kTopicImu, transport::kImuReader,
      [&](const msg::Imu& m, const transport::SampleMeta&) {
        std::lock_guard<std::mutex> l(mu);
        got.push_back(m);
      });

  int exit_code = -1;
  std::string log;
  {
    test::ChildProcess svc(
        {test::BuildPath("services/imu_can_reader/roamer_imu_can_reader"), "--config",
         std::string(ROAMER_CONFIG_DIR) + "/imu_can_reader.yaml", "--vehicle", ds->vehicle_path(),
         "--set", "source=candump", "--set", "candump.path=" + ds->paths().imu_candump, "--set",
         "candump.rate_factor=" + std::to_string(kRate), "--set",
         "candump.duration_s=" + std::to_string(kStretchS), "--set",
         "candump.wait_for_subscribers_s=15"},
        {{"ROAMER_DOMAIN_ID", std::to_string(domain)}},
        std::string(ROAMER_BINARY_DIR) + "/test_imu_can_reader.log");
    exit_code = svc.Wait(60.0);  // exits 0 by itself after the stretch (stop_at_end)
    log = svc.ReadLog();
  }  // the ChildProcess destructor kills the service if it is still running (also on failure)
  ASSERT_EQ(exit_code, 0) << log;
  // A clean stop waited for every sample to be acknowledged; the listener may still be handing
  // the last ones over: wait for the count (bounded), not for a fixed time.
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
       std::chrono::steady_clock::now() < until;) {
    {
      std::lock_guard<std::mutex> l(mu);
      if (got.size() >= expected.size()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  reader->Close();

  std::lock_guard<std::mutex> l(mu);
  // Count: every complete group of the stretch, once, in order.
  ASSERT_EQ(got.size(), expected.size()) << log;
  const double accel_lsb = vehicle.imu.accel_lsb_mps2;
  const double gyro_lsb = vehicle.imu.gyro_lsb_radps;
  double max_accel_err = 0.0, max_gyro_err = 0.0, max_step_err_s = 0.0;
  std::vector<double> latency_s;
  for (size_t k = 0; k < got.size(); ++k) {
    const msg::Imu& m = got[k];
    ASSERT_EQ(m.header().seq(), k);
    ASSERT_EQ(m.sensor_sample_time(), expected[k]) << "sample " << k;
    const auto it = by_ticks.find(m.sensor_sample_time());
    ASSERT_NE(it, by_ticks.end());
    const sim::ImuModelSample& s = samples[it->second];
    EXPECT_EQ(m.status(), s.status);
    EXPECT_EQ(m.header().frame_id(), "imu");
    for (int a = 0; a < 3; ++a) {
      max_accel_err = std::max(max_accel_err, std::abs(m.accel_mps2()[a] - s.accel_mps2[a]));
      max_gyro_err = std::max(max_gyro_err, std::abs(m.gyro_radps()[a] - s.gyro_radps[a]));
    }
    latency_s.push_back((m.header().stamp_ns() - s.stamp_true_ns) * 1e-9);
    EXPECT_GT(m.header().publish_stamp_ns(), m.header().stamp_ns());  // replayed 2023 log, now 20xx
    if (k > 0) {
      const sim::ImuModelSample& prev = samples[by_ticks[got[k - 1].sensor_sample_time()]];
      const double step = (m.header().stamp_ns() - got[k - 1].header().stamp_ns()) * 1e-9 -
                          (s.stamp_true_ns - prev.stamp_true_ns) * 1e-9;
      if (k > 800) max_step_err_s = std::max(max_step_err_s, std::abs(step));
    }
  }
  // Values: exactly the simulator's measurements up to the CAN quantisation (half an LSB).
  EXPECT_LE(max_accel_err, 0.5 * accel_lsb + 1e-12);
  EXPECT_LE(max_gyro_err, 0.5 * gyro_lsb + 1e-12);
  // Stamps: the true instants plus a constant (the minimum receive latency); after the first 2 s
  // the spread of (stamp − true) stays within 20 µs though receive jitter has a 100 µs mean and
  // multi-ms spikes, and consecutive stamps step like the true instants within 10 µs (0.4 % of a
  // period; measured 6.8 µs: the line tilts when a bin enters or leaves the 30 s window).
  const std::vector<double> settled(latency_s.begin() + 800, latency_s.end());
  const double spread_s = Percentile(settled, 1.0) - Percentile(settled, 0.0);
  EXPECT_LT(spread_s, 20e-6);
  EXPECT_GT(Percentile(settled, 0.5), 0.0);
  EXPECT_LT(Percentile(settled, 0.5), 5e-3);
  EXPECT_LT(max_step_err_s, 10e-6);
  // Rate: the sensor rate in host time, 400 Hz × (1 + clock drift), from the published stamps.
  const double rate_hz =
      (got.size() - 1) /
      ((got.back().header().stamp_ns() - got.front().header().stamp_ns()) * 1e-9);
  const double true_rate_hz =
      1.0 / sim::ImuModel(*drive, vehicle.imu, sc.imu, ds->seed()).true_period_s();
  EXPECT_NEAR(rate_hz, true_rate_hz, 0.002);
  std::printf(
      "imu_can_reader replay: %zu samples, rate %.5f Hz (true %.5f), max |accel err| %.5f "
      "m/s^2 (LSB/2 %.5f), max |gyro err| %.6f rad/s (LSB/2 %.6f), latency median %.1f us, "
      "spread %.2f us, max step err %.3f us\n",
      got.size(), rate_hz, true_rate_hz, max_accel_err, 0.5 * accel_lsb, max_gyro_err,
      0.5 * gyro_lsb, Percentile(settled, 0.5) * 1e6, spread_s * 1e6, max_step_err_s * 1e6);
}

}  // namespace
}  // namespace roamer
