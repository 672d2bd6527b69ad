// GIVEN a publisher process on a private domain WHEN it writes every topic type THEN a subscriber
// in this process receives each sample intact (two processes over loopback / shared memory).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include <unistd.h>
#include <vector>

#include "roamer/testing/child_process.h"
#include "roamer/transport/dds.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"
#include "samples.h"

using namespace roamer;

template <typename Msg>
struct Inbox {
  std::mutex mu;
  std::vector<Msg> got;
  void Push(const Msg& m) {
    std::lock_guard<std::mutex> l(mu);
    got.push_back(m);
  }
  size_t size() {
    std::lock_guard<std::mutex> l(mu);
    return got.size();
  }
};

TEST(TransportPubSub, EveryTopicTypeCrossesProcesses) {
  const int domain = test::TestDomainId(120);
  ::setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  ::setenv("ROAMER_PROFILES", ROAMER_DEPLOY_DIR "/profiles/roamer_profiles.xml", 1);
  constexpr int kN = 20;
  Inbox<msg::Imu> imu;
  Inbox<msg::RadarVelocity> radar;
  Inbox<msg::LidarOdometry> lidar;
  Inbox<msg::State> state;
  Inbox<msg::SensorStatus> status;
  Inbox<msg::ServiceHealth> health;
  {
    transport::ParticipantOptions po;
    po.name = "test_subscriber";
    auto p = transport::Participant::Create(po);
    auto r1 = p->CreateReader<msg::ImuPubSubType>("test/imu", "imu_reader", [&](const msg::Imu& m, const transport::SampleMeta&) { imu.Push(m); });
    auto r2 = p->CreateReader<msg::RadarVelocityPubSubType>("test/radar", "radar_reader", [&](const msg::RadarVelocity& m, const transport::SampleMeta&) { radar.Push(m); });
    auto r3 = p->CreateReader<msg::LidarOdometryPubSubType>("test/lidar", "lidar_reader", [&](const msg::LidarOdometry& m, const transport::SampleMeta&) { lidar.Push(m); });
    auto r4 = p->CreateReader<msg::StatePubSubType>("test/state", "state_reader", [&](const msg::State& m, const transport::SampleMeta&) { state.Push(m); });
    auto r5 = p->CreateReader<msg::SensorStatusPubSubType>("test/status", "status_reader", [&](const msg::SensorStatus& m, const transport::SampleMeta&) { status.Push(m); });
    auto r6 = p->CreateReader<msg::ServiceHealthPubSubType>("test/health", "health_reader", [&](const msg::ServiceHealth& m, const transport::SampleMeta&) { health.Push(m); });

    // Readiness from this side: each reader has matched the publisher's writer. Only then may
    // the publisher start its (volatile) burst; it waits for this file.
    const std::string ready_file = std::string(ROAMER_BINARY_DIR) + "/test_pubsub_ready." + std::to_string(::getpid());
    std::remove(ready_file.c_str());
    test::ChildProcess pub({test::BuildPath("tests/transport/roamer_test_publisher"), std::to_string(kN), ready_file},
                              {{"ROAMER_DOMAIN_ID", std::to_string(domain)}},
                              std::string(ROAMER_BINARY_DIR) + "/test_publisher.log");
    const auto tm = std::chrono::steady_clock::now();
    while (!(r1->MatchedWriters() >= 1 && r2->MatchedWriters() >= 1 && r3->MatchedWriters() >= 1 &&
             r4->MatchedWriters() >= 1 && r5->MatchedWriters() >= 1 && r6->MatchedWriters() >= 1)) {
      ASSERT_LT(std::chrono::steady_clock::now() - tm, std::chrono::seconds(20))
          << "readers did not match the publisher's writers\n" << pub.ReadLog();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    { std::FILE* f = std::fopen(ready_file.c_str(), "w"); ASSERT_NE(f, nullptr); std::fclose(f); }
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
      if (imu.size() >= kN && radar.size() >= kN && lidar.size() >= kN && state.size() >= kN &&
          health.size() >= 1 && status.size() >= 1)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(pub.Wait(20.0), 0) << pub.ReadLog();
    std::remove(ready_file.c_str());
    std::printf("received imu %zu radar %zu lidar %zu state %zu status %zu health %zu\n", imu.size(),
                radar.size(), lidar.size(), state.size(), status.size(), health.size());
    r1->Close(); r2->Close(); r3->Close(); r4->Close(); r5->Close(); r6->Close();
  }
  ASSERT_EQ(imu.got.size(), static_cast<size_t>(kN));
  ASSERT_EQ(radar.got.size(), static_cast<size_t>(kN));
  ASSERT_EQ(lidar.got.size(), static_cast<size_t>(kN));
  ASSERT_EQ(state.got.size(), static_cast<size_t>(kN));
  // Status and health are KEEP_LAST 1 writers: a subscriber may see only the newest of a burst.
  ASSERT_GE(status.got.size(), 1u);
  ASSERT_GE(health.got.size(), 1u);
  for (int i = 0; i < kN; ++i) {
    EXPECT_EQ(imu.got[i], test::MakeImu(i));
    EXPECT_EQ(radar.got[i], test::MakeRadar(i));
    EXPECT_EQ(lidar.got[i], test::MakeLidar(i));
    EXPECT_EQ(state.got[i], test::MakeState(i));
  }
  EXPECT_EQ(status.got.back().sensors().at(0).reason(), "no odometry for 0.26 s");
  EXPECT_EQ(health.got.back().counters().at(0).name(), "published");
}

TEST(TransportPubSub, DomainFromEnvironmentIsValidated) {
  ::setenv("ROAMER_DOMAIN_ID", "abc", 1);
  EXPECT_THROW(transport::ResolveDomainId(0), transport::TransportError);
  ::setenv("ROAMER_DOMAIN_ID", "300", 1);
  EXPECT_THROW(transport::ResolveDomainId(0), transport::TransportError);
  ::setenv("ROAMER_DOMAIN_ID", "17", 1);
  EXPECT_EQ(transport::ResolveDomainId(0), 17);
  ::unsetenv("ROAMER_DOMAIN_ID");
  EXPECT_EQ(transport::ResolveDomainId(5), 5);
}
