// Test helper process: publishes N samples of every topic type with known contents, waiting
// until at least one reader matched each writer, then lingers so reliable delivery completes.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "roamer/transport/dds.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"
#include "samples.h"

using namespace roamer;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20;
  transport::ParticipantOptions po;
  po.name = "test_publisher";
  auto p = transport::Participant::Create(po);
  auto imu = p->CreateWriter<msg::ImuPubSubType>("test/imu", "imu_writer");
  auto radar = p->CreateWriter<msg::RadarVelocityPubSubType>("test/radar", "radar_writer");
  auto lidar = p->CreateWriter<msg::LidarOdometryPubSubType>("test/lidar", "lidar_writer");
  auto state = p->CreateWriter<msg::StatePubSubType>("test/state", "state_writer");
  auto status = p->CreateWriter<msg::SensorStatusPubSubType>("test/status", "status_writer");
  auto health = p->CreateWriter<msg::ServiceHealthPubSubType>("test/health", "health_writer");
  const auto t0 = std::chrono::steady_clock::now();
  while (imu->MatchedReaders() < 1 || radar->MatchedReaders() < 1 || lidar->MatchedReaders() < 1 ||
         state->MatchedReaders() < 1 || status->MatchedReaders() < 1 || health->MatchedReaders() < 1) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(20)) {
      std::fprintf(stderr, "no subscriber matched\n");
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (int i = 0; i < n; ++i) {
    auto a = test::MakeImu(i);
    auto b = test::MakeRadar(i);
    auto c = test::MakeLidar(i);
    auto d = test::MakeState(i);
    auto e = test::MakeStatus(i);
    auto f = test::MakeHealth(i);
    if (!imu->Write(a) || !radar->Write(b) || !lidar->Write(c) || !state->Write(d) || !status->Write(e) ||
        !health->Write(f)) {
      std::fprintf(stderr, "write failed at %d\n", i);
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  std::printf("published %d of each type\n", n);
  return 0;
}
