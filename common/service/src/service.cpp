#include "roamer/service/service.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "roamer/config/vehicle_yaml.h"
#include "roamer/service/log.h"
#include "roamer/service/realtime.h"
#include "roamer/service/service_params.h"
#include "roamer/service/systemd_notify.h"
#include "roamer/service/writer_tracker.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/Health.h"
#include "roamer_msgs/HealthPubSubTypes.h"

namespace roamer::service {

// ---------------------------------------------------------------- HealthReport / RateMeter
void HealthReport::Increment(const std::string& c, uint64_t n) {
  std::lock_guard<std::mutex> l(mu_);
  counters_[c] += n;
}
void HealthReport::Set(const std::string& c, uint64_t v) {
  std::lock_guard<std::mutex> l(mu_);
  counters_[c] = v;
}
void HealthReport::SetRate(const std::string& name, double hz) {
  std::lock_guard<std::mutex> l(mu_);
  rates_[name] = hz;
}
void HealthReport::SetDegraded(const std::string& detail) {
  std::lock_guard<std::mutex> l(mu_);
  state_ = msg::SERVICE_DEGRADED;
  detail_ = detail;
}
void HealthReport::SetRunning(const std::string& detail) {
  std::lock_guard<std::mutex> l(mu_);
  state_ = msg::SERVICE_RUNNING;
  detail_ = detail;
}
uint64_t HealthReport::Get(const std::string& c) const {
  std::lock_guard<std::mutex> l(mu_);
  auto it = counters_.find(c);
  return it == counters_.end() ? 0 : it->second;
}
HealthReport::Snapshot HealthReport::Take() const {
  std::lock_guard<std::mutex> l(mu_);
  Snapshot s;
  s.state = state_;
  s.detail = detail_;
  s.counters.assign(counters_.begin(), counters_.end());
  s.rates.assign(rates_.begin(), rates_.end());
  return s;
}

double RateMeter::Sample(int64_t now_ns) {
  const uint64_t c = count_.load();
  double hz = 0.0;
  if (last_ns_ != 0 && now_ns > last_ns_) hz = (c - last_count_) * 1e9 / static_cast<double>(now_ns - last_ns_);
  last_count_ = c;
  last_ns_ = now_ns;
  return hz;
}

void Context::RequestStop(int exit_code) {
  exit_code_.store(exit_code);
  stop_->store(true);
}

// ---------------------------------------------------------------- RunService
namespace {

std::atomic<bool> g_stop{false};

/// Bound on the wait for acknowledgments at a clean stop [s].
constexpr double kStopAckTimeoutS = 1.0;

void OnSignal(int) { g_stop.store(true); }

void InstallSignalHandlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

struct Args {
  std::string config, vehicle, profiles;
  int domain = -1;
  std::vector<std::pair<std::string, std::string>> sets;
  bool print_config = false;
  double hang_after_s = -1.0;
};

[[noreturn]] void Usage(const ServiceInfo& info, int code) {
  std::fprintf(code ? stderr : stdout,
               "%s — %s\n"
               "usage: roamer_%s [--config FILE] [--vehicle FILE] [--profiles FILE] [--domain N]\n"
               "                 [--set key=value ...] [--print-config] [--fault-hang-after S]\n",
               info.name.c_str(), info.description.c_str(), info.name.c_str());
  std::exit(code);
}

Args ParseArgs(int argc, char** argv, const ServiceInfo& info) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "roamer_%s: %s needs a value\n", info.name.c_str(), k.c_str());
        std::exit(1);
      }
      return argv[++i];
    };
    if (k == "--config") a.config = value();
    else if (k == "--vehicle") a.vehicle = value();
    else if (k == "--profiles") a.profiles = value();
    else if (k == "--domain") {
      const std::string v = value();
      char* end = nullptr;
      a.domain = static_cast<int>(std::strtol(v.c_str(), &end, 10));
      if (*end || v.empty()) {
        std::fprintf(stderr, "roamer_%s: --domain expects an integer, got '%s'\n", info.name.c_str(), v.c_str());
        std::exit(1);
      }
    } else if (k == "--set") {
      const std::string kv = value();
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        std::fprintf(stderr, "roamer_%s: --set expects key=value, got '%s'\n", info.name.c_str(), kv.c_str());
        std::exit(1);
      }
      a.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (k == "--print-config") a.print_config = true;
    else if (k == "--fault-hang-after") a.hang_after_s = std::atof(value().c_str());
    else if (k == "--help" || k == "-h") Usage(info, 0);
    else {
      std::fprintf(stderr, "roamer_%s: unknown argument '%s'\n", info.name.c_str(), k.c_str());
      Usage(info, 1);
    }
  }
  return a;
}

std::string DefaultConfigPath(const std::string& name) {
  if (const char* d = std::getenv("ROAMER_CONFIG_DIR"); d && *d) return std::string(d) + "/" + name + ".yaml";
  return "/etc/roamer/" + name + ".yaml";
}

void PublishHealth(transport::Writer<msg::ServiceHealthPubSubType>& w, const std::string& name,
                   const HealthReport::Snapshot& s, uint8_t state, double uptime_s, uint32_t seq) {
  msg::ServiceHealth m;
  FillHeader(m.header(), transport::HostNowNs(), seq, "");
  m.service(name);
  m.pid(static_cast<uint32_t>(::getpid()));
  m.state(state);
  m.detail(s.detail.substr(0, 127));
  m.uptime_s(uptime_s);
  for (const auto& [k, v] : s.rates) {
    if (m.rates().size() >= 16) break;
    msg::Rate r;
    r.name(k.substr(0, 47));
    r.hz(static_cast<float>(v));
    m.rates().push_back(r);
  }
  for (const auto& [k, v] : s.counters) {
    if (m.counters().size() >= 48) break;
    msg::Counter c;
    c.name(k.substr(0, 47));
    c.value(v);
    m.counters().push_back(c);
  }
  w.Write(m);
}

/// The realtime block plus ROAMER_CPU_AFFINITY (the environment file's CPU list, systemd's
/// CPUAffinity= takes no variables): it pins every role that has no `cpus` of its own.
RealtimeParams WithAffinityFromEnv(RealtimeParams rt) {
  if (const char* env = std::getenv("ROAMER_CPU_AFFINITY"); env && *env) {
    std::vector<int> cpus;
    std::string why;
    if (!ParseCpuList(env, &cpus, &why)) throw config::ConfigError("ROAMER_CPU_AFFINITY: " + why);
    if (rt.dds.cpus.empty()) rt.dds.cpus = cpus;
    if (rt.main.cpus.empty()) rt.main.cpus = cpus;
  }
  return rt;
}

/// Applies one role's policy to the calling thread; a refusal is logged once and counted.
void ApplyRole(const char* role, const ThreadPolicy& p, HealthReport* health) {
  const ApplyResult r = ApplyToCurrentThread(p);
  if (!r.applied) {
    LogWarn(std::string("realtime: ") + role + " threads keep their scheduling: " + r.message);
    health->Increment("realtime_not_permitted");
  }
}

}  // namespace

int RunService(int argc, char** argv, const ServiceInfo& info, const NodeFactory& factory) {
  InstallSignalHandlers();
  SetLogIdentity(info.name);
  const Args args = ParseArgs(argc, argv, info);
  Context ctx;
  ctx.name_ = info.name;
  ctx.stop_ = &g_stop;
  double health_period_s = 1.0;
  std::unique_ptr<transport::Writer<msg::ServiceHealthPubSubType>> health_writer;
  // Another live instance of this service on the domain shows as a second health writer with
  // our service name (a second unit, a manual start beside systemd's): it is logged and reported
  // ("duplicate_instances", state degraded), because both would publish the same topics.
  std::unique_ptr<transport::Reader<msg::ServiceHealthPubSubType>> health_reader;
  std::mutex peers_mu;
  std::unique_ptr<WriterTracker> peers;
  uint64_t own_health_id = 0;
  std::unique_ptr<Node> node;
  try {
    ctx.config_path_ = args.config.empty() ? DefaultConfigPath(info.name) : args.config;
    ctx.config_ = std::make_unique<config::ParamReader>(config::ParamReader::FromFile(ctx.config_path_));
    for (const auto& [k, v] : args.sets) ctx.config_->Override(k, v);
    ctx.vehicle_path_ = args.vehicle.empty() ? config::DirOf(ctx.config_path_) + "/vehicle.yaml" : args.vehicle;
    ctx.vehicle_ = config::LoadVehicleFile(ctx.vehicle_path_);

    (void)ctx.config_->Child("service");  // a service file must have its service: map
    const ServiceParams sp = LoadServiceParams(*ctx.config_);
    health_period_s = sp.health_period_s;
    const int domain_id = sp.domain_id;
    SetLogLevel(sp.log_level);
    const std::string profiles = args.profiles.empty() ? sp.profiles_file : args.profiles;
    const RealtimeParams rt = WithAffinityFromEnv(sp.realtime);

    if (args.print_config) {
      // Validate the node's keys too: construct nothing on the bus, just read them.
      if (!info.check_config) throw config::ConfigError("--print-config: this service has no config check");
      info.check_config(ctx);
      ctx.config_->Finish();
      std::printf("# %s: effective configuration from %s\n%s", info.name.c_str(), ctx.config_path_.c_str(),
                  config::FormatEffective(*ctx.config_).c_str());
      return 0;
    }

    transport::ParticipantOptions po;
    po.name = "roamer_" + info.name;
    po.identity = info.name;
    po.profiles_file = profiles;
    po.domain_id = args.domain >= 0 ? args.domain : domain_id;
    if (args.domain >= 0) ::setenv("ROAMER_DOMAIN_ID", std::to_string(args.domain).c_str(), 1);
    ctx.health_.Set("realtime_not_permitted", 0);
    bool locked = false;
    if (rt.lock_memory) {
      if (const ApplyResult r = LockMemory(); r.applied) {
        locked = true;
      } else {
        LogWarn("realtime: " + r.message);
        ctx.health_.Increment("realtime_not_permitted");
      }
    }
    // Fast DDS 2.9 cannot be told how to schedule its threads; they inherit the creator's policy,
    // so this thread takes the dds role while it creates the participant (its receive and event
    // threads start then), and the main role afterwards (the node's threads inherit that).
    const std::vector<int> before = ThreadIds();
    ApplyRole("dds", rt.dds, &ctx.health_);
    ctx.participant_ = transport::Participant::Create(po);
    ApplyRole("main", rt.main, &ctx.health_);
    std::string threads = "main " + DescribeThread(static_cast<int>(::getpid()));
    for (int tid : ThreadIds())
      if (std::find(before.begin(), before.end(), tid) == before.end()) threads += "; dds " + DescribeThread(tid);
    LogInfo("realtime: " + std::string(locked ? "memory locked" : "memory not locked") + "; threads: " +
            threads);
    health_writer = ctx.participant_->CreateWriter<msg::ServiceHealthPubSubType>(transport::kTopicHealth,
                                                                                 transport::kHealthWriter);
    own_health_id = health_writer->Id();
    // Live = heard within three of our heartbeat periods (+1 s): instances share the config.
    peers = std::make_unique<WriterTracker>(static_cast<int64_t>((3.0 * health_period_s + 1.0) * 1e9));
    health_reader = ctx.participant_->CreateReader<msg::ServiceHealthPubSubType>(
        transport::kTopicHealth, transport::kHealthReader,
        [&, own_health_id](const msg::ServiceHealth& m, const transport::SampleMeta& meta) {
          if (m.service() != info.name || meta.writer_id == own_health_id) return;
          std::lock_guard<std::mutex> l(peers_mu);
          if (m.state() == msg::SERVICE_STOPPING) peers->Gone(info.name, meta.writer_id);
          else peers->Seen(info.name, meta.writer_id, meta.reception_ns, "pid " + std::to_string(m.pid()));
        });
    node = factory(ctx);
    ctx.config_->Finish();
  } catch (const std::exception& e) {
    LogError(std::string("start-up failed: ") + e.what());
    node.reset();
    if (health_reader) health_reader->Close();
    health_reader.reset();
    health_writer.reset();
    ctx.participant_.reset();
    return 1;
  }

  LogInfo("configuration " + ctx.config_path_ + " (vehicle " + ctx.vehicle_path_ + "), domain " +
          std::to_string(ctx.participant_->domain_id()) + ", profiles " + ctx.participant_->profiles_file() +
          ", " + ctx.participant_->participant_summary() + ":\n" + config::FormatEffective(*ctx.config_));

  SystemdNotifier notifier;
  notifier.Ready();
  LogInfo(std::string("ready") + (notifier.watchdog_usec() ? ", watchdog " + std::to_string(notifier.watchdog_usec() / 1000) + " ms" : ""));
  const auto t_start = std::chrono::steady_clock::now();
  auto next_health = t_start;
  uint32_t health_seq = 0;
  int reported_others = 0;
  int exit_code = 0;
  try {
    while (!g_stop.load()) {
      const auto now = std::chrono::steady_clock::now();
      const double uptime_s = std::chrono::duration<double>(now - t_start).count();
      if (args.hang_after_s >= 0.0 && uptime_s > args.hang_after_s) {
        // Fault injection: a hung main loop. Signals still stop us; the watchdog is not pinged.
        LogWarn("fault injection: main loop hangs now (no more watchdog pings)");
        while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        break;
      }
      node->Spin();
      notifier.MaybePingWatchdog(transport::HostNowNs());
      if (now >= next_health) {
        const int64_t now_ns = transport::HostNowNs();
        node->UpdateHealth(now_ns);
        int others = 0;
        std::string who;
        {
          std::lock_guard<std::mutex> l(peers_mu);
          peers->Prune(now_ns);
          others = peers->Live(info.name, now_ns);
          for (const auto& d : peers->LiveDetails(info.name, now_ns)) who += (who.empty() ? "" : ", ") + d;
        }
        if (others != reported_others) {
          if (others > 0)
            LogWarn("another instance of " + info.name + " is running on domain " +
                    std::to_string(ctx.participant_->domain_id()) + " (" + who + "): both publish the same topics");
          else
            LogInfo("no other instance of " + info.name + " on the domain any more");
          reported_others = others;
        }
        ctx.health_.Set("duplicate_instances", static_cast<uint64_t>(others));
        HealthReport::Snapshot snap = ctx.health_.Take();
        if (others > 0) {
          snap.state = msg::SERVICE_DEGRADED;
          snap.detail = "another instance on the domain (" + who + ")";
        }
        PublishHealth(*health_writer, info.name, snap, snap.state, uptime_s, health_seq++);
        next_health = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(health_period_s));
      }
    }
    exit_code = ctx.exit_code();
  } catch (const std::exception& e) {
    LogError(std::string("run-time failure: ") + e.what());
    exit_code = 2;
  }
  notifier.Stopping();
  LogInfo("stopping");
  PublishHealth(*health_writer, info.name, ctx.health_.Take(), msg::SERVICE_STOPPING,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(), health_seq++);
  // A clean stop loses nothing: the node's writers and the health writer still exist, so wait
  // (bounded: a reader that died without unmatching must not hold the stop) until every matched
  // reliable reader acknowledged what was written.
  if (!ctx.participant_->WaitForAcknowledgments(kStopAckTimeoutS))
    LogWarn("stopping: not every reliable sample was acknowledged within " + std::to_string(kStopAckTimeoutS) + " s");
  node.reset();
  health_reader->Close();
  health_reader.reset();
  health_writer.reset();
  ctx.participant_.reset();
  LogInfo("stopped, exit code " + std::to_string(exit_code));
  return exit_code;
}

}  // namespace roamer::service
