// Example: a controller's view of ROAMER's state.
//
// It subscribes to roamer/state with the "state_reader_control" QoS profile (best effort, keep
// last 1: a controller wants the newest state, never a backlog; a 50 ms deadline so the
// middleware tells it when the estimator goes quiet), and each control tick (here 50 Hz) uses the
// newest sample: body-frame velocity for speed control, pose for path tracking, mode and flags to
// decide whether to trust it.
//
// It also reads roamer/estimator_status (reliable, keep last 1, ~10 Hz) and gates its speed on
// it, as a controller should: full speed only while the estimator fuses radar consistently and
// keeps up. The speed limit drops to a crawl when the radar's test ratio (median whitened residual
// over its gate) has been above 1 for more than 1 s (the radar disagrees with the estimate), when
// no radar was fused for 1 s, when the State says "behind" (inputs wait) or degraded, or when no
// status arrived for 0.5 s (the estimator cannot say how it is).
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
#include "roamer_msgs/EstimatorStatusPubSubTypes.h"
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
  double max_speed_mps = 10.0;    ///< when the estimator is trusted
  double crawl_speed_mps = 1.0;   ///< when it is not
};

/// The speed a controller may command, from the estimator's status and the State's flags.
struct SpeedGate {
  int64_t radar_bad_since_ns = -1;  ///< host time the radar's test ratio went above 1
  const char* reason = "no status yet";

  double Limit(const std::optional<roamer::msg::EstimatorStatus>& st, int64_t st_arrival_ns, uint32_t state_flags,
               int64_t now_ns, const Options& o) {
    auto slow = [&](const char* why) {
      reason = why;
      return o.crawl_speed_mps;
    };
    if (!st || now_ns - st_arrival_ns > 500'000'000) return slow("no estimator status for 0.5 s");
    if (state_flags & roamer::msg::STATE_FLAG_BEHIND) return slow("estimator behind");
    if (st->degradation() != roamer::msg::DEGRADATION_NOMINAL) return slow("estimator degraded");
    const roamer::msg::SensorFusion* radar = nullptr;
    for (const auto& f : st->sensors())
      if (f.sensor() == "radar") radar = &f;
    if (!radar || radar->since_fused_s() < 0.0f || radar->since_fused_s() > 1.0f)
      return slow("no radar fused for 1 s");
    if (radar->test_ratio() > 1.0f) {
      if (radar_bad_since_ns < 0) radar_bad_since_ns = now_ns;
      if (now_ns - radar_bad_since_ns > 1'000'000'000) return slow("radar test ratio > 1 for 1 s");
    } else {
      radar_bad_since_ns = -1;
    }
    reason = "ok";
    return o.max_speed_mps;
  }
};

int Run(const Options& o) {
  const double seconds = o.seconds;

  using roamer::msg::State;
  std::mutex mu;
  std::optional<State> latest;
  std::optional<roamer::msg::EstimatorStatus> status;
  int64_t status_arrival_ns = 0;
  SpeedGate gate;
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
    auto status_reader = participant->CreateReader<roamer::msg::EstimatorStatusPubSubType>(
        roamer::transport::kTopicEstimatorStatus, roamer::transport::kEstimatorStatusReader,
        [&](const roamer::msg::EstimatorStatus& m, const roamer::transport::SampleMeta& meta) {
          std::lock_guard<std::mutex> l(mu);
          status = m;
          status_arrival_ns = meta.reception_ns;
        });

    const auto t0 = std::chrono::steady_clock::now();
    int tick = 0;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the 50 Hz control tick
      if (seconds > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) break;
      std::optional<State> s;
      double limit_mps = 0.0;
      {
        std::lock_guard<std::mutex> l(mu);
        s = latest;
        limit_mps = gate.Limit(status, status_arrival_ns, s ? s->flags() : 0u, roamer::transport::HostNowNs(), o);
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
                  " deadline_misses=%u flags=0x%x speed_limit=%.1f m/s (%s)\n",
                  Mode(s->mode()), speed, v[0], v[1], v[2], p[0], p[1], p[2], age_ms, deadline_misses.load(),
                  s->flags(), limit_mps, gate.reason);
      std::fflush(stdout);
    }
    status_reader->Close();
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
