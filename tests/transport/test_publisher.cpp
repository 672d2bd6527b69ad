// Test helper process: publishes N samples of every topic type with known contents.
//   roamer_test_publisher N READY_FILE
// Starts writing only when (a) every writer has matched a reader and (b) READY_FILE exists: the
// subscriber creates it once each of its readers has matched this process's writer (a volatile
// reader drops samples from a writer it has not matched yet, whatever the writer believes). Exits
// once every reliable reader acknowledged every sample (bounded), so nothing is lost at exit.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <unistd.h>

#include "roamer/transport/dds.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"
#include "samples.h"

using namespace roamer;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: roamer_test_publisher N READY_FILE\n");
    return 1;
  }
  const int n = std::atoi(argv[1]);
  const std::string ready_file = argv[2];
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
         state->MatchedReaders() < 1 || status->MatchedReaders() < 1 || health->MatchedReaders() < 1 ||
         ::access(ready_file.c_str(), F_OK) != 0) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(20)) {
      std::fprintf(stderr, "no subscriber matched (or %s never appeared)\n", ready_file.c_str());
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
  }
  // History depths (imu 200, radar 100, lidar 50, state 40) hold all N <= 40 samples, so a
  // reliable writer keeps each until acknowledged; keep-last-1 status/health keep the newest.
  const bool acked = imu->WaitForAcknowledgments(10.0) && radar->WaitForAcknowledgments(10.0) &&
                     lidar->WaitForAcknowledgments(10.0) && state->WaitForAcknowledgments(10.0) &&
                     status->WaitForAcknowledgments(10.0) && health->WaitForAcknowledgments(10.0);
  if (!acked) {
    std::fprintf(stderr, "not every sample was acknowledged within 10 s\n");
    return 4;
  }
  std::printf("published %d of each type\n", n);
  return 0;
}
