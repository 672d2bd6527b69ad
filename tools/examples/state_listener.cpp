// Example: a controller's view of ROAMER's state.
//
// It subscribes to roamer/state with the "state_reader_control" QoS profile (best effort, keep
// last 1: a controller wants the newest state, never a backlog; a 50 ms deadline so the
// middleware tells it when the estimator goes quiet), and each control tick (here 50 Hz) uses the
// newest sample: body-frame velocity for speed control, pose for path tracking, mode and flags to
// decide whether to trust it.
//
//   ROAMER_DOMAIN_ID=0 roamer_example_state_listener [--seconds S]
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>

#include "roamer/cli/cli.h"
#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/StatePubSubTypes.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }
const char* Mode(uint8_t m) {
  static const char* kNames[] = {"INITIALISING", "IMU_ONLY", "LI", "RI", "LRI"};
  return m < 5 ? kNames[m] : "?";
}

struct Options {
  double seconds = -1.0;  ///< -1: until SIGINT/SIGTERM
};

int Run(const Options& o) {
  const double seconds = o.seconds;

  using roamer::msg::State;
  std::mutex mu;
  std::optional<State> latest;
  std::atomic<uint32_t> deadline_misses{0};
  std::atomic<int32_t> writers_alive{0};
  try {
    roamer::transport::ParticipantOptions po;
    po.name = "example_state_listener";
    auto participant = roamer::transport::Participant::Create(po);
    roamer::transport::ReaderEvents events;
    events.on_deadline_missed = [&](uint32_t total) { deadline_misses.store(total); };
    events.on_liveliness_changed = [&](int32_t alive, int32_t) { writers_alive.store(alive); };
    auto reader = participant->CreateReader<roamer::msg::StatePubSubType>(
        roamer::transport::kTopicState, roamer::transport::kStateReaderControl,
        [&](const State& s, const roamer::transport::SampleMeta&) {
          std::lock_guard<std::mutex> l(mu);
          latest = s;
        },
        events);

    const auto t0 = std::chrono::steady_clock::now();
    int tick = 0;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the 50 Hz control tick
      if (seconds > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) break;
      std::optional<State> s;
      {
        std::lock_guard<std::mutex> l(mu);
        s = latest;
      }
      if (++tick % 25 != 0) continue;  // print twice a second; a controller would act every tick
      if (!s) {
        std::printf("no state yet (writers alive: %d)\n", writers_alive.load());
        continue;
      }
      const double age_ms = (roamer::transport::HostNowNs() - s->header().publish_stamp_ns()) * 1e-6;
      const auto& v = s->v_body_mps();
      const auto& p = s->p_world_imu_m();
      const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1]);
      std::printf("mode=%s speed=%.2f m/s v_body=[%.2f %.2f %.2f] p=[%.1f %.1f %.1f] age=%.1f ms"
                  " deadline_misses=%u flags=0x%x\n",
                  Mode(s->mode()), speed, v[0], v[1], v[2], p[0], p[1], p[2], age_ms, deadline_misses.load(),
                  s->flags());
      std::fflush(stdout);
    }
    reader->Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example_state_listener: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Example: a controller's view of roamer/state (domain from ROAMER_DOMAIN_ID).",
               "roamer_example_state_listener"};
  app.add_option("--seconds", o.seconds, "stop after S seconds")->check(roamer::cli::kPositive);
  if (auto code = roamer::cli::Parse(app, argc, argv, 1)) return *code;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return Run(o);
}
