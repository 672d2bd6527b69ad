// Test helper process for the DDS-Security tests: a participant that tries to inject LiDAR
// odometry and to read the State, and reports what it achieved as one JSON line on exit.
//
//   roamer_security_probe [--identity NAME] [--publish-lidar] [--subscribe-state] [--duration S]
//                         [--until-state N]
//
// The profile and identity files come from the environment like any participant's
// (ROAMER_DDS_PROFILE, ROAMER_SECURITY_DIR, ...). With --publish-lidar it publishes a fake scan at
// 10 Hz: 5 cm of sideways motion, a covariance of 1e-8 on the diagonal (far tighter than any real
// scan), and frame_id "intruder-9f3c" so a capture or a recording can be searched for it. It runs
// for S seconds, until SIGINT/SIGTERM, or (--until-state) until it has received N State samples.
// Exit: 0 ran, 3 a writer or reader was refused (message on stderr), 1 start-up error.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"

using namespace roamer;

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct Options {
  std::string identity;
  bool publish_lidar = false;
  bool subscribe_state = false;
  double duration_s = 1e9;
  uint64_t until_state = 0;
};

msg::LidarOdometry FakeScan(uint32_t seq) {
  msg::LidarOdometry m;
  const int64_t now = transport::HostNowNs();
  m.header().stamp_ns(now);
  m.header().publish_stamp_ns(now);
  m.header().seq(seq);
  m.header().frame_id("intruder-9f3c");
  m.stamp_prev_ns(now - 100000000LL);
  m.chain_id(0);
  m.p_prev_curr_m({1.0, 0.05, 0.0});
  m.q_prev_curr_xyzw({0.0, 0.0, 0.0, 1.0});
  std::array<double, 36> cov{};
  for (int i = 0; i < 6; ++i) cov[i * 6 + i] = 1e-8;
  m.covariance(cov);
  m.quality(1.0f);
  return m;
}
}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--identity" && i + 1 < argc)
      o.identity = argv[++i];
    else if (a == "--publish-lidar")
      o.publish_lidar = true;
    else if (a == "--subscribe-state")
      o.subscribe_state = true;
    else if (a == "--duration" && i + 1 < argc)
      o.duration_s = std::atof(argv[++i]);
    else if (a == "--until-state" && i + 1 < argc)
      o.until_state = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(
          stderr,
          "usage: %s [--identity NAME] [--publish-lidar] [--subscribe-state] [--duration S] "
          "[--until-state N]\n",
          argv[0]);
      return 1;
    }
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::unique_ptr<transport::Participant> p;
  try {
    transport::ParticipantOptions po;
    po.name = "security_probe";
    po.identity = o.identity;
    p = transport::Participant::Create(po);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "start-up failed: %s\n", e.what());
    return 1;
  }
  std::unique_ptr<transport::Writer<msg::LidarOdometryPubSubType>> lidar;
  std::unique_ptr<transport::Reader<msg::StatePubSubType>> state;
  std::atomic<int32_t> state_matched_max{0};
  try {
    if (o.publish_lidar)
      lidar = p->CreateWriter<msg::LidarOdometryPubSubType>(transport::kTopicLidarOdometry,
                                                            transport::kLidarWriter);
    if (o.subscribe_state) {
      transport::ReaderEvents ev;
      ev.on_matched = [&](int32_t n) {
        int32_t cur = state_matched_max.load();
        while (n > cur && !state_matched_max.compare_exchange_weak(cur, n)) {
        }
      };
      state = p->CreateReader<msg::StatePubSubType>(transport::kTopicState, transport::kStateReader,
                                                    nullptr, ev);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "refused: %s\n", e.what());
    std::printf("{\"refused\": true}\n");
    return 3;
  }
  std::fprintf(stderr, "probe running (secure=%d)\n", p->secure() ? 1 : 0);
  uint64_t written = 0, write_failures = 0;
  int32_t lidar_matched_max = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0;
  uint32_t seq = 0;
  while (!g_stop && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() <
                        o.duration_s) {
    if (o.until_state > 0 && state && state->received() >= o.until_state) break;
    if (lidar) {
      auto m = FakeScan(seq++);
      if (lidar->Write(m))
        ++written;
      else
        ++write_failures;
      lidar_matched_max = std::max(lidar_matched_max, lidar->MatchedReaders());
    }
    next += std::chrono::milliseconds(lidar ? 100 : 10);
    std::this_thread::sleep_until(next);
  }
  std::printf(
      "{\"refused\": false, \"secure\": %s, \"lidar_written\": %llu, \"lidar_write_failures\": "
      "%llu, "
      "\"lidar_matched_max\": %d, \"state_received\": %llu, \"state_matched_max\": %d}\n",
      p->secure() ? "true" : "false", static_cast<unsigned long long>(written),
      static_cast<unsigned long long>(write_failures), lidar_matched_max,
      static_cast<unsigned long long>(state ? state->received() : 0), state_matched_max.load());
  std::fflush(stdout);
  state.reset();
  lidar.reset();
  return 0;
}
