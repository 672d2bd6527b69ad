// Cost of the secure DDS profile (README "Security"): the State (400 Hz) from one process to
// another over loopback, once under the plain profile and once under the secure one, in the same
// run. Latency = reception time − the writer's source timestamp (one host clock); CPU = user+system
// time of the publisher process and of the subscriber process over the publishing phase, as % of
// one core. Discovery and the security handshake are excluded (the publisher starts after
// matching).
//
//   bench_security --security-dir DIR [--duration S] [--rate HZ]
//
// DIR is a provisioned directory (tools/security/roamer_provision init DIR); the publisher runs as
// the fusion_smoother identity, the subscriber as the planner. Never pass/fail.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/StatePubSubTypes.h"

using namespace roamer;

namespace {

struct Options {
  std::string security_dir;
  std::string role = "sub";
  std::string profile;
  double duration_s = 20.0;
  double rate_hz = 400.0;
};

double CpuSeconds(const rusage& r) {
  return r.ru_utime.tv_sec + r.ru_utime.tv_usec * 1e-6 + r.ru_stime.tv_sec +
         r.ru_stime.tv_usec * 1e-6;
}

void SelectProfile(const Options& o) {
  ::setenv("ROAMER_DDS_PROFILE", o.profile.c_str(), 1);
  if (o.profile == "secure")
    ::setenv("ROAMER_SECURITY_DIR", o.security_dir.c_str(), 1);
  else
    ::unsetenv("ROAMER_SECURITY_DIR");
}

int Publish(const Options& o) {
  SelectProfile(o);
  transport::ParticipantOptions po;
  po.name = "bench_security_pub";
  po.identity = "fusion_smoother";
  auto p = transport::Participant::Create(po);
  auto w = p->CreateWriter<msg::StatePubSubType>(transport::kTopicState, transport::kStateWriter);
  const auto t_match = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (w->MatchedReaders() < 1) {
    if (std::chrono::steady_clock::now() > t_match) {
      std::fprintf(stderr, "bench_security: no reader matched in 30 s (%s)\n", o.profile.c_str());
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  msg::State m;
  m.header().frame_id("world");
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / o.rate_hz));
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0;
  uint32_t seq = 0;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(o.duration_s)) {
    m.header().stamp_ns(transport::HostNowNs());
    m.header().publish_stamp_ns(m.header().stamp_ns());
    m.header().seq(seq++);
    m.p_world_imu_m({0.001 * seq, 2.0, 3.0});
    w->Write(m);
    next += period;
    std::this_thread::sleep_until(next);
  }
  // The last samples are delivered before the participant goes: wait for the reader's
  // acknowledgments (bounded), not for a fixed time.
  if (!w->WaitForAcknowledgments(5.0)) std::fprintf(stderr, "bench_security: last samples not acknowledged in 5 s\n");
  return 0;
}

int RunProfile(const Options& o, const char* self) {
  SelectProfile(o);
  std::mutex mu;
  std::vector<double> latency_us;
  latency_us.reserve(static_cast<size_t>(o.duration_s * o.rate_hz * 1.1));
  transport::ParticipantOptions po;
  po.name = "bench_security_sub";
  po.identity = "planner";
  auto p = transport::Participant::Create(po);
  auto r = p->CreateReader<msg::StatePubSubType>(
      transport::kTopicState, transport::kStateReader,
      [&](const msg::State&, const transport::SampleMeta& meta) {
        std::lock_guard<std::mutex> l(mu);
        latency_us.push_back((meta.reception_ns - meta.source_timestamp_ns) * 1e-3);
      });
  rusage self0{};
  getrusage(RUSAGE_SELF, &self0);
  const pid_t child = fork();
  if (child == 0) {
    const std::string d = std::to_string(o.duration_s), hz = std::to_string(o.rate_hz);
    execl(self, self, "--role", "pub", "--profile", o.profile.c_str(), "--security-dir",
          o.security_dir.c_str(), "--duration", d.c_str(), "--rate", hz.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage child_usage{};
  if (wait4(child, &status, 0, &child_usage) != child || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_security: publisher failed (%s)\n", o.profile.c_str());
    return 1;
  }
  rusage self1{};
  getrusage(RUSAGE_SELF, &self1);
  r->Close();
  std::vector<double> l;
  {
    std::lock_guard<std::mutex> lock(mu);
    l = latency_us;
  }
  if (l.empty()) {
    std::fprintf(stderr, "bench_security: no sample received (%s)\n", o.profile.c_str());
    return 1;
  }
  std::sort(l.begin(), l.end());
  auto pct = [&](double q) { return l[std::min(l.size() - 1, static_cast<size_t>(q * l.size()))]; };
  // The child's CPU includes its start-up and matching; the subscriber's covers the same span.
  const double wall_s = o.duration_s;
  std::printf("%-8s %8zu %10.1f %10.1f %10.1f %12.1f %12.1f\n", o.profile.c_str(), l.size(),
              pct(0.5), pct(0.99), l.back(), 100.0 * CpuSeconds(child_usage) / wall_s,
              100.0 * (CpuSeconds(self1) - CpuSeconds(self0)) / wall_s);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--security-dir")
      o.security_dir = v;
    else if (k == "--duration")
      o.duration_s = std::atof(v.c_str());
    else if (k == "--rate")
      o.rate_hz = std::atof(v.c_str());
    else if (k == "--role")
      o.role = v;
    else if (k == "--profile")
      o.profile = v;
    else {
      std::fprintf(stderr, "usage: %s --security-dir DIR [--duration S] [--rate HZ]\n", argv[0]);
      return 1;
    }
  }
  if (o.security_dir.empty() || !(o.duration_s > 0) || !(o.rate_hz > 0)) {
    std::fprintf(stderr, "usage: %s --security-dir DIR [--duration S] [--rate HZ]\n", argv[0]);
    return 1;
  }
  try {
    if (o.role == "pub") return Publish(o);
    if (!std::getenv("ROAMER_DOMAIN_ID"))
      ::setenv("ROAMER_DOMAIN_ID", std::to_string(200 + getpid() % 30).c_str(), 1);
    std::printf(
        "State %.0f Hz for %.0f s per profile, publisher and subscriber as two processes over "
        "loopback\n",
        o.rate_hz, o.duration_s);
    std::printf("%-8s %8s %10s %10s %10s %12s %12s\n", "profile", "samples", "p50 [us]", "p99 [us]",
                "max [us]", "pub CPU [%]", "sub CPU [%]");
    for (const char* prof : {"simple", "secure"}) {
      o.profile = prof;
      if (int rc = RunProfile(o, argv[0]); rc != 0) return rc;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_security: %s\n", e.what());
    return 1;
  }
  return 0;
}
