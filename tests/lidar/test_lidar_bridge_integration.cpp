// GIVEN the simulated default drive (fixture dataset_default_s1) WHEN the real roamer_lidar_bridge
// process replays its LiDAR odometry file on a private DDS domain THEN a subscriber here receives
// one relative factor per consecutive pose pair, and each factor matches the truth's IMU motion
// between the two scan times within the simulated odometry noise (which it could not if the
// extrinsic conversion were wrong: the LiDAR is yawed 90°, so a wrong frame turns 1 m of forward
// motion into 1 m of sideways error).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numeric>
#include <thread>
#include <vector>

#include "roamer/convert/convert.h"
#include "roamer/config/lidar_yaml.h"
#include "roamer/eval/metrics.h"
#include "roamer/formats/tum.h"
#include "roamer/lidar/datagram.h"
#include "roamer/testing/child_process.h"
#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"

namespace roamer {
namespace {

const std::string kDataset = std::string(ROAMER_BINARY_DIR) + "/datasets/default_s1";

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(LidarBridgeIntegration, ReplayedDriveMatchesTruthRelativeMotion) {
  auto lidar = formats::ReadTumFile(kDataset + "/lidar_odometry.tum");
  auto truth = formats::ReadTumFile(kDataset + "/truth.tum");
  ASSERT_TRUE(lidar) << lidar.reason << " (fixture dataset_default_s1 missing?)";
  ASSERT_TRUE(truth) << truth.reason;
  ASSERT_GT(lidar->size(), 500u);

  const int domain = test::TestDomainId(62);
  ::setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  // Every factor must arrive: KEEP_ALL histories (see ProfilesWithKeepAll).
  const std::string profiles = test::ProfilesWithKeepAll(
      std::string(ROAMER_BINARY_DIR) + "/test_lidar_bridge_profiles.xml", {"lidar_writer", "lidar_reader"});
  ::setenv("ROAMER_PROFILES", profiles.c_str(), 1);

  std::mutex mu;
  std::vector<LidarOdometryMeasurement> got;
  transport::ParticipantOptions po;
  po.name = "test_lidar_subscriber";
  auto participant = transport::Participant::Create(po);
  auto reader = participant->CreateReader<msg::LidarOdometryPubSubType>(
      transport::kTopicLidarOdometry, transport::kLidarReader,
      [&](const msg::LidarOdometry& m, const transport::SampleMeta&) {
        std::lock_guard<std::mutex> l(mu);
        LidarOdometryMeasurement meas;
        EXPECT_TRUE(convert::FromMsg(m, &meas)) << "non-unit quaternion in seq " << m.header().seq();
        got.push_back(meas);
      });

  // ×25 of real time: the ~110 s drive takes ~5 s, still paced (not as fast as possible).
  int exit_code = -1;
  std::string log;
  {
    test::ChildProcess bridge(
        {test::BuildPath("services/lidar_bridge/roamer_lidar_bridge"), "--config",
         std::string(ROAMER_CONFIG_DIR) + "/lidar_bridge.yaml", "--vehicle",
         kDataset + "/vehicle.yaml", "--set",
         "source.file.path=" + kDataset + "/lidar_odometry.tum", "--set", "source.file.mode=rate",
         "--set", "source.file.rate_factor=25", "--set", "bridge.wait_for_subscribers_s=15"},
        {{"ROAMER_DOMAIN_ID", std::to_string(domain)}},
        std::string(ROAMER_BINARY_DIR) + "/test_lidar_bridge.log");
    exit_code = bridge.Wait(60.0);  // exits 0 by itself after the last pose (stop_at_end)
    log = bridge.ReadLog();
  }  // the ChildProcess destructor kills the bridge if it is still running (also on failure)
  ASSERT_EQ(exit_code, 0) << log;
  // A clean stop waited for every sample to be acknowledged; the listener may still be handing
  // the last ones over: wait for the count (bounded), not for a fixed time.
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
       std::chrono::steady_clock::now() < until;) {
    {
      std::lock_guard<std::mutex> l(mu);
      if (got.size() + 1 >= lidar->size()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  reader->Close();

  std::lock_guard<std::mutex> l(mu);
  // One factor per consecutive pair: the simulated drive has no upstream reset.
  EXPECT_EQ(got.size(), lidar->size() - 1) << log;
  ASSERT_GT(got.size(), 500u);
  for (size_t k = 1; k < got.size(); ++k) {
    EXPECT_EQ(got[k].stamp_prev_ns, got[k - 1].stamp_ns) << k;
    EXPECT_EQ(got[k].chain_id, got[0].chain_id) << k;
    EXPECT_EQ(got[k].seq, got[k - 1].seq + 1) << k;
  }

  // Truth IMU poses at both scan times (interpolated; the scans fall on IMU sample instants).
  std::vector<formats::TumPose> at_prev, at_curr;
  for (const auto& m : got) {
    formats::TumPose a, b;
    a.stamp_ns = m.stamp_prev_ns;
    b.stamp_ns = m.stamp_ns;
    at_prev.push_back(a);
    at_curr.push_back(b);
  }
  eval::AssociationParams ap;
  ap.method = eval::AssociationMethod::kInterpolate;
  const eval::AssociatedPoses tp = eval::AssociatePoses(*truth, at_prev, ap);
  const eval::AssociatedPoses tc = eval::AssociatePoses(*truth, at_curr, ap);
  ASSERT_EQ(tp.truth.size(), got.size());
  ASSERT_EQ(tc.truth.size(), got.size());

  std::vector<double> trans_err, rot_err, step;
  for (size_t k = 0; k < got.size(); ++k) {
    const Pose3 T_true = tp.truth[k].pose.Inverse() * tc.truth[k].pose;
    const Pose3 E = T_true.Inverse() * got[k].T_prev_curr;
    trans_err.push_back(E.p.norm());
    rot_err.push_back(LogSO3(E.R).norm());
    step.push_back(T_true.p.norm());
  }
  const double rms_t =
      std::sqrt(std::inner_product(trans_err.begin(), trans_err.end(), trans_err.begin(), 0.0) /
                trans_err.size());
  const double p50 = Percentile(trans_err, 0.5), p99 = Percentile(trans_err, 0.99);
  const double rot_p50 = Percentile(rot_err, 0.5), rot_p99 = Percentile(rot_err, 0.99);
  std::printf(
      "factors %zu, mean step %.3f m; translation error median %.4f m, p99 %.4f m, "
      "rms %.4f m; rotation error median %.2e rad, p99 %.2e rad\n",
      got.size(), std::accumulate(step.begin(), step.end(), 0.0) / step.size(), p50, p99, rms_t,
      rot_p50, rot_p99);
  // The simulated odometry (scenario defaults): per-pose jitter σ 8 mm per axis (so ≈ 11 mm per
  // axis on an increment, ≈ 20 mm in 3D), 0.3 % step noise, ≤ 1 % scale error on ~1 m steps,
  // 0.4 mrad rotation jitter; rare persistent outlier jumps (σ 0.5 m) hit single increments.
  EXPECT_LT(p50, 0.04);
  EXPECT_LT(p99, 0.08);
  EXPECT_LT(rot_p50, 2e-3);
  EXPECT_LT(rot_p99, 5e-3);
  // The configured (constant) covariance arrives rotated into the IMU frame with the adjoint.
  const config::LidarBridgeParams cfg = config::LoadLidarBridgeFile(
      std::string(ROAMER_CONFIG_DIR) + "/lidar_bridge.yaml", kDataset + "/vehicle.yaml");
  Mat6 cov_l = Mat6::Zero();
  const double vr = cfg.chain.rot_sigma_rad * cfg.chain.rot_sigma_rad;
  const double vt = cfg.chain.trans_sigma_m * cfg.chain.trans_sigma_m;
  cov_l.diagonal() << vr, vr, vr, vt, vt, vt;
  const Mat6 expect = lidar::LidarOdometryChain::CovarianceToImuFrame(cfg.chain.T_imu_lidar, cov_l);
  EXPECT_LT((got[0].covariance - expect).norm(), 1e-12 * expect.norm()) << got[0].covariance;
  EXPECT_GT(std::abs(expect(3, 1)), 0.0);  // lever arm 0.9 m up: pitch couples into x translation
}

// GIVEN a TUM file whose first line is stamped an hour in the future WHEN the bridge replays it
// THEN that line alone is rejected (counted by reason in the end-of-file line) and the rest makes
// factors (exit 0); GIVEN a file that is mostly unusable THEN the bridge says so and exits 2.
TEST(LidarBridgeIntegration, BadTumStampsAreCountedAndAMostlyBadFileFails) {
  const int domain = test::TestDomainId(64);
  auto run = [&](const std::string& name, const std::string& text, std::string* log) {
    const std::string path = std::string(ROAMER_BINARY_DIR) + "/" + name;
    std::ofstream(path) << text;
    test::ChildProcess bridge(
        {test::BuildPath("services/lidar_bridge/roamer_lidar_bridge"), "--config",
         std::string(ROAMER_CONFIG_DIR) + "/lidar_bridge.yaml", "--set", "source.file.path=" + path,
         "--set", "source.file.mode=as_fast_as_possible"},
        {{"ROAMER_DOMAIN_ID", std::to_string(domain)}}, path + ".log");
    const int code = bridge.Wait(30.0);
    *log = bridge.ReadLog();
    return code;
  };
  std::string text = "1700003600.0 9 0 0 0 0 0 1\n";
  for (int k = 0; k < 10; ++k)
    text += std::to_string(1700000000 + k) + ".0 " + std::to_string(k) + " 0 0 0 0 0 1\n";
  std::string log;
  EXPECT_EQ(run("future_first_line.tum", text, &log), 0) << log;
  EXPECT_NE(log.find("10 poses, 9 factors, 1 lines rejected, 1 stamp_ahead_of_successor"), std::string::npos)
      << log;
  std::string bad = "1700000000.0 0 0 0 0 0 0 1\n";
  for (int k = 0; k < 5; ++k) bad += "1600000000.0 0 0 0 0 0 0 1\n";  // back in time
  EXPECT_EQ(run("mostly_bad.tum", bad, &log), 2) << log;
  EXPECT_NE(log.find("the pose file is mostly unusable: 5 of 6 data lines rejected"), std::string::npos) << log;
}

// GIVEN the bridge listening for UDP datagrams on loopback WHEN a fake odometry sends a straight
// drive, one corrupt datagram, and restarts (sequence back to 0) THEN factors arrive in the IMU
// frame (LiDAR x is IMU y), the corrupt datagram is dropped, and no factor spans the restart.
TEST(LidarBridgeIntegration, UdpInputThroughTheService) {
  const int domain = test::TestDomainId(63);
  ::setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  // The same profiles file as the first test: a process loads one profiles file (dds.cpp).
  ::setenv("ROAMER_PROFILES",
           test::ProfilesWithKeepAll(std::string(ROAMER_BINARY_DIR) + "/test_lidar_bridge_profiles.xml",
                                     {"lidar_writer", "lidar_reader"})
               .c_str(),
           1);
  // A free port: bind an ephemeral one, note it, release it for the bridge.
  const int probe = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  ::inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  ASSERT_EQ(::bind(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  ::getsockname(probe, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  ::close(probe);

  std::mutex mu;
  std::vector<LidarOdometryMeasurement> got;
  std::atomic<int> matched{0};
  transport::ParticipantOptions po;
  po.name = "test_lidar_udp_subscriber";
  auto participant = transport::Participant::Create(po);
  transport::ReaderEvents ev;
  ev.on_matched = [&](int32_t n) { matched = n; };
  auto reader = participant->CreateReader<msg::LidarOdometryPubSubType>(
      transport::kTopicLidarOdometry, transport::kLidarReader,
      [&](const msg::LidarOdometry& m, const transport::SampleMeta&) {
        std::lock_guard<std::mutex> l(mu);
        LidarOdometryMeasurement meas;
        EXPECT_TRUE(convert::FromMsg(m, &meas)) << "non-unit quaternion in seq " << m.header().seq();
        got.push_back(meas);
      },
      ev);
  test::ChildProcess bridge(
      {test::BuildPath("services/lidar_bridge/roamer_lidar_bridge"), "--config",
       std::string(ROAMER_CONFIG_DIR) + "/lidar_bridge.yaml", "--set", "source.type=udp", "--set",
       "source.udp.port=" + std::to_string(port)},
      {{"ROAMER_DOMAIN_ID", std::to_string(domain)}},
      std::string(ROAMER_BINARY_DIR) + "/test_lidar_bridge_udp.log");
  for (int i = 0; i < 300 && matched.load() == 0 && bridge.Running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GT(matched.load(), 0) << bridge.ReadLog();
  // Reader-side matching is not enough: the bridge's writer must have matched this reader too,
  // or its first factors go to nobody. The bridge reports its matched readers on health.
  bool writer_matched = false;
  {
    std::atomic<bool> seen{false};
    auto health = participant->CreateReader<msg::ServiceHealthPubSubType>(
        transport::kTopicHealth, transport::kHealthReader,
        [&](const msg::ServiceHealth& h, const transport::SampleMeta&) {
          if (h.service() != "lidar_bridge") return;
          for (const auto& c : h.counters())
            if (c.name() == "readers_matched" && c.value() > 0) seen = true;
        });
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
         !seen.load() && std::chrono::steady_clock::now() < until && bridge.Running();)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    writer_matched = seen.load();
    health->Close();
  }
  ASSERT_TRUE(writer_matched) << bridge.ReadLog();

  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  auto send = [&](const std::vector<uint8_t>& d) {
    ::sendto(tx, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  };
  const int64_t t0 = transport::HostNowNs();
  auto pose = [&](uint32_t seq, int k, double x) {
    lidar::LidarPoseSample s;
    s.seq = seq;
    s.stamp_ns = t0 + int64_t{100'000'000} * k;
    s.p_odom_lidar_m = Vec3(x, 0, 0);
    return lidar::EncodeLidarDatagram(s);
  };
  for (int k = 0; k < 10; ++k) send(pose(static_cast<uint32_t>(k), k, 1.0 * k));
  std::vector<uint8_t> bad = pose(10, 10, 10.0);
  bad[25] ^= 0x10;
  send(bad);
  // The upstream restarts: sequence from 0, its origin where the vehicle now is.
  for (int k = 0; k < 5; ++k) send(pose(static_cast<uint32_t>(k), 11 + k, 1.0 * k));
  ::close(tx);
  for (int i = 0; i < 100; ++i) {
    {
      std::lock_guard<std::mutex> l(mu);
      if (got.size() >= 13) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(bridge.Stop(), 0) << bridge.ReadLog();
  reader->Close();
  std::lock_guard<std::mutex> l(mu);
  ASSERT_EQ(got.size(), 13u) << bridge.ReadLog();
  for (size_t k = 0; k < got.size(); ++k) {
    // 1 m along the LiDAR x is 1 m along the IMU y (vehicle.yaml: LiDAR yawed +90°).
    EXPECT_LT((got[k].T_prev_curr.p - Vec3(0, 1, 0)).norm(), 1e-9) << k;
    EXPECT_EQ(got[k].chain_id, got[0].chain_id + (k < 9 ? 0u : 1u)) << k;
  }
  EXPECT_EQ(got[9].stamp_prev_ns, t0 + int64_t{100'000'000} * 11);  // starts after the restart
}

}  // namespace
}  // namespace roamer
