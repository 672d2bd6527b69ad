// roamer_state_logger: subscribes to roamer/state and roamer/sensor_status on a domain and writes
//   PREFIX.tum           the estimate at IMU rate (T_world_imu, TUM, sample stamps)
//   PREFIX_velocity.csv  t_s,v_fwd_mps,v_lat_mps,v_vert_mps,vx_world,vy_world,vz_world,mode,flags
//   PREFIX_arrivals.csv  host_s,stamp_s,mode  for every State (gaps, restarts)
//   PREFIX_smoothed.tum  the smoothed newest node after every solve (roamer/state_smoothed)
//   PREFIX_smoothed_arrivals.csv  host_s,stamp_s,state_stamp_s  per smoothed node: its arrival, its
//                        stamp and the newest State stamp then (their difference: how far the
//                        solver is behind the IMU-rate output)
//   PREFIX_status.csv    host_s,stamp_s,sensor,state,since_s,reason  at every change of a sensor's state
// until SIGINT/SIGTERM or --seconds. Used by the demo and by the fault-injection tests, which read
// these files to measure detection times, gaps and errors against the truth.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "roamer/cli/cli.h"
#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

struct Options {
  std::string prefix;
  int domain = -1;        ///< -1: ROAMER_DOMAIN_ID or 0
  double seconds = -1.0;  ///< -1: until SIGINT/SIGTERM
};

void AddOptions(CLI::App& app, Options* o) {
  app.add_option("--prefix", o->prefix, "path prefix of the files written")->required();
  app.add_option("--domain", o->domain, "DDS domain (default: ROAMER_DOMAIN_ID or 0)")->check(roamer::cli::kDomainId);
  app.add_option("--seconds", o->seconds, "stop after S seconds")->check(roamer::cli::kPositive);
}

int Run(const Options& o) {
  const std::string& prefix = o.prefix;
  const double seconds = o.seconds;
  if (o.domain >= 0) ::setenv("ROAMER_DOMAIN_ID", std::to_string(o.domain).c_str(), 1);
  FILE* tum = std::fopen((prefix + ".tum").c_str(), "w");
  FILE* vel = std::fopen((prefix + "_velocity.csv").c_str(), "w");
  FILE* arr = std::fopen((prefix + "_arrivals.csv").c_str(), "w");
  FILE* st = std::fopen((prefix + "_status.csv").c_str(), "w");
  FILE* sm = std::fopen((prefix + "_smoothed.tum").c_str(), "w");
  FILE* sma = std::fopen((prefix + "_smoothed_arrivals.csv").c_str(), "w");
  if (!tum || !vel || !arr || !st || !sm || !sma) {
    std::fprintf(stderr, "roamer_state_logger: cannot write %s.*\n", prefix.c_str());
    return 1;
  }
  std::fprintf(tum, "# t x y z qx qy qz qw  (T_world_imu from roamer/state)\n");
  std::fprintf(vel, "t_s,v_fwd_mps,v_lat_mps,v_vert_mps,vx_world,vy_world,vz_world,mode,flags\n");
  std::fprintf(arr, "host_s,stamp_s,mode\n");
  std::fprintf(st, "host_s,stamp_s,sensor,state,since_s,reason\n");
  std::fprintf(sma, "host_s,stamp_s,state_stamp_s\n");
  std::mutex mu;
  double newest_state_s = 0.0;
  std::map<std::string, int> last_state;
  size_t n_states = 0;
  try {
    roamer::transport::ParticipantOptions po;
    po.name = "roamer_state_logger";
    auto p = roamer::transport::Participant::Create(po);
    auto sr = p->CreateReader<roamer::msg::StatePubSubType>(
        roamer::transport::kTopicState, roamer::transport::kStateReader,
        [&](const roamer::msg::State& s, const roamer::transport::SampleMeta& meta) {
          std::lock_guard<std::mutex> l(mu);
          const double t = s.header().stamp_ns() * 1e-9;
          std::fprintf(arr, "%.6f,%.6f,%u\n", meta.reception_ns * 1e-9, t, s.mode());
          ++n_states;
          newest_state_s = std::max(newest_state_s, t);
          if (s.mode() == 0) return;  // initialising: no estimate yet
          const auto& pp = s.p_world_imu_m();
          const auto& q = s.q_world_imu_xyzw();
          std::fprintf(tum, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t, pp[0], pp[1], pp[2], q[0], q[1], q[2], q[3]);
          const auto& vb = s.v_body_mps();
          const auto& vw = s.v_world_mps();
          std::fprintf(vel, "%.9f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%u,%u\n", t, vb[0], vb[1], vb[2], vw[0], vw[1], vw[2],
                       s.mode(), s.flags());
        });
    auto smr = p->CreateReader<roamer::msg::StatePubSubType>(
        roamer::transport::kTopicStateSmoothed, roamer::transport::kStateReader,
        [&](const roamer::msg::State& s, const roamer::transport::SampleMeta& meta) {
          std::lock_guard<std::mutex> l(mu);
          std::fprintf(sma, "%.6f,%.6f,%.6f\n", meta.reception_ns * 1e-9, s.header().stamp_ns() * 1e-9, newest_state_s);
          const auto& pp = s.p_world_imu_m();
          const auto& q = s.q_world_imu_xyzw();
          std::fprintf(sm, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", s.header().stamp_ns() * 1e-9, pp[0], pp[1], pp[2],
                       q[0], q[1], q[2], q[3]);
        });
    auto ss = p->CreateReader<roamer::msg::SensorStatusPubSubType>(
        roamer::transport::kTopicSensorStatus, roamer::transport::kStatusReader,
        [&](const roamer::msg::SensorStatus& m, const roamer::transport::SampleMeta& meta) {
          std::lock_guard<std::mutex> l(mu);
          for (const auto& s : m.sensors()) {
            const std::string name = s.sensor().to_string();
            auto it = last_state.find(name);
            if (it != last_state.end() && it->second == s.state()) continue;
            last_state[name] = s.state();
            std::string reason = s.reason().to_string();
            for (char& c : reason)
              if (c == ',') c = ';';
            std::fprintf(st, "%.6f,%.6f,%s,%u,%.6f,%s\n", meta.reception_ns * 1e-9, m.header().stamp_ns() * 1e-9,
                         name.c_str(), s.state(), s.since_ns() * 1e-9, reason.c_str());
            std::fflush(st);
          }
        });
    const auto t0 = std::chrono::steady_clock::now();
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (seconds > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) break;
    }
    sr->Close();
    smr->Close();
    ss->Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_state_logger: %s\n", e.what());
    return 1;
  }
  for (FILE* f : {tum, vel, arr, st, sm, sma}) std::fclose(f);
  std::fprintf(stderr, "roamer_state_logger: %zu states\n", n_states);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Writes roamer/state, roamer/state_smoothed and roamer/sensor_status to files.", "roamer_state_logger"};
  AddOptions(app, &o);
  if (auto code = roamer::cli::Parse(app, argc, argv, 1)) return *code;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return Run(o);
}
