// The real services as processes:
//   --print-config validates the node's keys too (range, unknown, duplicate), without a bus;
//   two instances of one service on a domain are reported on both health topics and by the
//   supervisor, and two writers on a sensor topic by the supervisor;
//   the smoother publishes roamer/estimator_status, which says what was fused.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>

#include "roamer/testing/child_process.h"
#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/EstimatorStatusPubSubTypes.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"

namespace roamer {
namespace {

const std::string kConfig = ROAMER_CONFIG_DIR;

struct Outcome {
  int code;
  std::string log;
};

Outcome PrintConfig(const std::string& service, std::vector<std::string> extra, const std::string& config = "") {
  std::vector<std::string> argv = {test::BuildPath("services/" + service + "/roamer_" + service), "--config",
                                   config.empty() ? kConfig + "/" + service + ".yaml" : config, "--vehicle",
                                   kConfig + "/vehicle.yaml"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back("--print-config");
  test::ChildProcess p(argv, {}, std::string(ROAMER_BINARY_DIR) + "/test_print_config_" + service + ".log");
  Outcome r;
  r.code = p.Wait(30.0);
  r.log = p.ReadLog();
  return r;
}

// GIVEN a node key out of range and an unknown node key WHEN --print-config THEN exit 1 with one
// line naming the key; the good config prints the node's effective values and exits 0.
TEST(PrintConfig, ValidatesTheNodeKeys) {
  Outcome r = PrintConfig("fusion_smoother", {"--set", "smoother.lag_s=-1", "--set", "smoother.bogus=1"});
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find("key 'smoother.lag_s'"), std::string::npos) << r.log;
  r = PrintConfig("fusion_smoother", {"--set", "smoother.lag_s=1e9"});
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find("key 'smoother.lag_s': must be in (0, 30] s, got 1000000000"), std::string::npos) << r.log;
  r = PrintConfig("fusion_smoother", {"--set", "smoother.bogus=1"});
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find("unknown key(s): smoother.bogus"), std::string::npos) << r.log;
  r = PrintConfig("fusion_smoother", {});
  EXPECT_EQ(r.code, 0) << r.log;
  EXPECT_NE(r.log.find("smoother.lag_s = 1.5"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("node.max_prior_age_s = "), std::string::npos) << r.log;
}

TEST(PrintConfig, EveryServiceChecksItsOwnKeys) {
  const std::map<std::string, std::string> node_key = {
      {"supervisor", "supervisor.publish_period_s"}, {"radar_driver", "radar.cfar.pfa"},
      {"lidar_bridge", "bridge.wait_for_subscribers_s"}, {"imu_can_reader", "xsens.output_rate_hz"},
      {"fusion_smoother", "node.max_prior_age_s"}};
  for (const auto& [service, key] : node_key) {
    const std::vector<std::string> needed;
    if (service == "radar_driver") {
      // A replay source without its dataset fails the check, as it would fail the start.
      Outcome none = PrintConfig(service, {"--set", "source.kind=simulation"});
      EXPECT_EQ(none.code, 1) << none.log;
      EXPECT_NE(none.log.find("key 'source.dataset_dir': required for kind simulation"), std::string::npos) << none.log;
    }
    Outcome good = PrintConfig(service, needed);
    EXPECT_EQ(good.code, 0) << service << "\n" << good.log;
    EXPECT_NE(good.log.find(key + " = "), std::string::npos) << service << " does not print " << key << "\n" << good.log;
    std::vector<std::string> bogus = needed;
    bogus.insert(bogus.end(), {"--set", "bogus_key=1"});
    Outcome bad = PrintConfig(service, bogus);
    EXPECT_EQ(bad.code, 1) << service << "\n" << bad.log;
    EXPECT_NE(bad.log.find("unknown key(s): bogus_key"), std::string::npos) << service << "\n" << bad.log;
  }
}

TEST(PrintConfig, DuplicateKeyInTheFileIsRejected) {
  std::ifstream in(kConfig + "/supervisor.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "  publish_period_s: 0.05";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  publish_period_s: 0.02\n");
  const std::string path = std::string(ROAMER_BINARY_DIR) + "/dup_supervisor.yaml";
  std::ofstream(path) << text;
  // vehicle.yaml is looked up beside the config unless given; PrintConfig passes it.
  Outcome r = PrintConfig("supervisor", {}, path);
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find("key 'supervisor.publish_period_s': appears twice"), std::string::npos) << r.log;
}

// Health of every writer on the domain, newest per (service, writer).
struct HealthInbox {
  std::mutex mu;
  std::map<std::pair<std::string, uint64_t>, msg::ServiceHealth> latest;
  void Push(const msg::ServiceHealth& m, uint64_t writer) {
    std::lock_guard<std::mutex> l(mu);
    latest[std::make_pair(m.service().to_string(), writer)] = m;
  }
  static uint64_t Counter(const msg::ServiceHealth& m, const std::string& name) {
    for (const auto& c : m.counters())
      if (c.name() == name) return c.value();
    return 0;
  }
  /// Number of writers of `service` whose newest health satisfies `pred`.
  template <typename Pred>
  int Count(const std::string& service, Pred pred) {
    std::lock_guard<std::mutex> l(mu);
    int n = 0;
    for (const auto& [k, m] : latest)
      if (k.first == service && pred(m)) ++n;
    return n;
  }
};

template <typename Cond>
bool WaitFor(Cond cond, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return cond();
}

// GIVEN two supervisors on one domain and two writers of LiDAR odometry WHEN they run THEN each
// supervisor reports the other instance on its health (degraded, duplicate_instances 1) and
// flags the duplicated service and the two LiDAR writers; when one stops cleanly the other
// clears the duplicate.
TEST(DuplicateInstances, AreReportedOnHealthAndBySupervisor) {
  const int domain = test::TestDomainId(170);
  ::setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  ::setenv("ROAMER_PROFILES", ROAMER_DEPLOY_DIR "/profiles/roamer_profiles.xml", 1);
  HealthInbox inbox;
  transport::ParticipantOptions po;
  po.name = "test_duplicates";
  auto p = transport::Participant::Create(po);
  auto health = p->CreateReader<msg::ServiceHealthPubSubType>(
      transport::kTopicHealth, transport::kHealthReader,
      [&](const msg::ServiceHealth& m, const transport::SampleMeta& meta) { inbox.Push(m, meta.writer_id); });
  auto lidar_a = p->CreateWriter<msg::LidarOdometryPubSubType>(transport::kTopicLidarOdometry, transport::kLidarWriter);
  auto lidar_b = p->CreateWriter<msg::LidarOdometryPubSubType>(transport::kTopicLidarOdometry, transport::kLidarWriter);
  auto start = [&](int k) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::BuildPath("services/supervisor/roamer_supervisor"), "--config",
                                 kConfig + "/supervisor.yaml"},
        std::map<std::string, std::string>{{"ROAMER_DOMAIN_ID", std::to_string(domain)}},
        std::string(ROAMER_BINARY_DIR) + "/test_duplicate_supervisor_" + std::to_string(k) + ".log");
  };
  auto a = start(0);
  auto b = start(1);
  auto logs = [&] { return a->ReadLog() + "\n----\n" + b->ReadLog(); };
  uint32_t seq = 0;
  auto both_flag = [&] {
    // Both LiDAR writers keep publishing while we wait (the supervisor counts live writers).
    for (auto* w : {lidar_a.get(), lidar_b.get()}) {
      msg::LidarOdometry m;
      m.header().seq(seq++);
      (void)w->Write(m);
    }
    return inbox.Count("supervisor", [](const msg::ServiceHealth& m) {
             return m.state() == msg::SERVICE_DEGRADED && HealthInbox::Counter(m, "duplicate_instances") == 1 &&
                    HealthInbox::Counter(m, "duplicate_services") == 1 &&
                    HealthInbox::Counter(m, "writers_lidar_odometry") == 2;
           }) == 2;
  };
  ASSERT_TRUE(WaitFor(both_flag, 20.0)) << logs();
  EXPECT_NE(a->ReadLog().find("another instance of supervisor is running"), std::string::npos) << logs();
  // A clean stop says goodbye: the other one clears the duplicate at its next heartbeat.
  EXPECT_EQ(b->Stop(10.0), 0) << logs();
  EXPECT_TRUE(WaitFor(
      [&] {
        return inbox.Count("supervisor", [](const msg::ServiceHealth& m) {
                 return m.state() != msg::SERVICE_STOPPING && HealthInbox::Counter(m, "duplicate_instances") == 0 &&
                        HealthInbox::Counter(m, "duplicate_services") == 0;
               }) == 1;
      },
      20.0))
      << logs();
  EXPECT_EQ(a->Stop(10.0), 0) << logs();
  health->Close();
}

// GIVEN the smoother fed only IMU samples at rest WHEN it initialises THEN roamer/estimator_status
// arrives (~10 Hz) and parses: IMU fused, no LiDAR or radar fused, and the State's flags say so
// although the mode (what the supervisor's silence lets it believe) is LRI.
TEST(EstimatorStatus, IsPublishedAndSaysWhatWasFused) {
  const int domain = test::TestDomainId(171);
  ::setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  ::setenv("ROAMER_PROFILES", ROAMER_DEPLOY_DIR "/profiles/roamer_profiles.xml", 1);
  transport::ParticipantOptions po;
  po.name = "test_estimator_status";
  auto p = transport::Participant::Create(po);
  std::mutex mu;
  std::optional<msg::EstimatorStatus> status;
  int statuses = 0;
  auto reader = p->CreateReader<msg::EstimatorStatusPubSubType>(
      transport::kTopicEstimatorStatus, transport::kEstimatorStatusReader,
      [&](const msg::EstimatorStatus& m, const transport::SampleMeta&) {
        std::lock_guard<std::mutex> l(mu);
        status = m;
        ++statuses;
      });
  auto imu = p->CreateWriter<msg::ImuPubSubType>(transport::kTopicImu, transport::kImuWriter);
  test::ChildProcess smoother(
      {test::BuildPath("services/fusion_smoother/roamer_fusion_smoother"), "--config", kConfig + "/fusion_smoother.yaml",
       "--vehicle", kConfig + "/vehicle.yaml"},
      {{"ROAMER_DOMAIN_ID", std::to_string(domain)}}, std::string(ROAMER_BINARY_DIR) + "/test_estimator_status.log");
  // The status comes even without input (the node publishes between empty batches).
  ASSERT_TRUE(WaitFor([&] { std::lock_guard<std::mutex> l(mu); return statuses > 0; }, 20.0)) << smoother.ReadLog();
  ASSERT_TRUE(WaitFor([&] { return imu->MatchedReaders() > 0; }, 10.0)) << smoother.ReadLog();
  // 3 s of IMU at rest, paced at 400 Hz of sample time.
  const int64_t t0 = transport::HostNowNs();
  uint32_t seq = 0;
  auto is_initialised = [&] {
    std::lock_guard<std::mutex> l(mu);
    return status && status->mode() == msg::MODE_LRI;
  };
  for (int k = 0; k < 1200; ++k) {
    msg::Imu m;
    m.header().stamp_ns(t0 + k * 2'500'000LL);
    m.header().seq(seq++);
    m.header().frame_id("imu");
    m.accel_mps2({0.0, 0.0, 9.80665});
    m.gyro_radps({0.0, 0.0, 0.0});
    (void)imu->Write(m);
    // A live IMU's clock: sample k goes out at its own stamp (400 Hz), as the reader would send it;
    // the assertions below wait for what the smoother reports, not for time.
    const int64_t due_ns = t0 + (k + 1) * 2'500'000LL - transport::HostNowNs();
    if (due_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(due_ns));
  }
  ASSERT_TRUE(WaitFor(is_initialised, 20.0)) << smoother.ReadLog();
  ASSERT_TRUE(WaitFor([&] {
    std::lock_guard<std::mutex> l(mu);
    return status->sensors().size() == 3 && status->sensors()[0].fused() > 0;
  }, 10.0)) << smoother.ReadLog();
  {
    std::lock_guard<std::mutex> l(mu);
    const msg::EstimatorStatus& st = *status;
    EXPECT_EQ(st.sensors()[0].sensor(), "imu");
    EXPECT_EQ(st.sensors()[1].sensor(), "lidar");
    EXPECT_EQ(st.sensors()[2].sensor(), "radar");
    EXPECT_EQ(st.sensors()[1].fused(), 0u);
    EXPECT_EQ(st.sensors()[2].fused(), 0u);
    EXPECT_EQ(st.sensors()[2].since_fused_s(), -1.0f);  // never
    EXPECT_EQ(st.sensors()[2].test_ratio(), -1.0f);
    EXPECT_EQ(st.flags() & (msg::STATE_FLAG_RADAR_FUSED | msg::STATE_FLAG_LIDAR_FUSED), 0u);
    EXPECT_EQ(st.degradation(), msg::DEGRADATION_NOMINAL);
    EXPECT_GT(st.solves(), 0u);
    EXPECT_EQ(st.queue_dropped(), 0u);
    EXPECT_GT(st.window_nodes(), 1u);
  }
  EXPECT_EQ(smoother.Stop(10.0), 0) << smoother.ReadLog();
  reader->Close();
}

}  // namespace
}  // namespace roamer
