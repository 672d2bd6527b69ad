#pragma once
// The skeleton shared by every ROAMER service (Fast DDS' hello_world shape): an application
// object with run()/stop(), signals routed to stop(), readiness and watchdog reported to systemd,
// and a ServiceHealth heartbeat on "roamer/health".
//
//   class RadarNode : public roamer::service::Node { ... };
//   int main(int argc, char** argv) {
//     return roamer::service::RunService(argc, argv, {"radar_driver", "Radar driver: ..."},
//         [](roamer::service::Context& ctx) { return std::make_unique<RadarNode>(ctx); });
//   }
//
// Command line (every service):
//   --config FILE     service YAML (default: $ROAMER_CONFIG_DIR/<name>.yaml, else /etc/roamer/<name>.yaml)
//   --vehicle FILE    vehicle YAML (default: vehicle.yaml beside the service config)
//   --profiles FILE   Fast DDS XML profiles (default: $ROAMER_PROFILES, installed, or source tree)
//   --domain N        DDS domain (ROAMER_DOMAIN_ID overrides config; --domain overrides both)
//   --set key=value   override one config value (YAML syntax), repeatable
//   --print-config    load and validate the whole config (the node's keys too), print every
//                     effective value, exit (1 on the first bad or unknown key)
//   --fault-hang-after S   fault injection: stop spinning (and pinging the watchdog) after S seconds
//
// Config: the service YAML has a `service:` map read here (domain_id, health_period_s, log_level)
// and the node's own keys. After the node is constructed, unknown keys are an error.
// Exit codes: 0 clean stop, 1 configuration/set-up error, 2 run-time failure reported by the node.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "roamer/config/param_reader.h"
#include "roamer/core/vehicle.h"
#include "roamer/transport/dds.h"

namespace roamer::service {

/// Counters and rates a node reports; thread-safe, cheap to update from callbacks.
class HealthReport {
 public:
  void Increment(const std::string& counter, uint64_t n = 1);
  void Set(const std::string& counter, uint64_t value);
  void SetRate(const std::string& name, double hz);
  /// 1 = running, 2 = degraded (with a reason); see Health.idl SERVICE_*.
  void SetDegraded(const std::string& detail);
  void SetRunning(const std::string& detail = "");
  uint64_t Get(const std::string& counter) const;

  struct Snapshot {
    uint8_t state = 1;
    std::string detail;
    std::vector<std::pair<std::string, uint64_t>> counters;
    std::vector<std::pair<std::string, double>> rates;
  };
  Snapshot Take() const;

 private:
  mutable std::mutex mu_;
  uint8_t state_ = 1;
  std::string detail_;
  std::map<std::string, uint64_t> counters_;
  std::map<std::string, double> rates_;
};

/// Counts events and reports their rate over the last reporting period.
class RateMeter {
 public:
  void Tick(uint64_t n = 1) { count_.fetch_add(n); }
  /// Rate since the previous call [Hz].
  double Sample(int64_t now_ns);

 private:
  std::atomic<uint64_t> count_{0};
  uint64_t last_count_ = 0;
  int64_t last_ns_ = 0;
};

class Context {
 public:
  const std::string& name() const { return name_; }
  /// The service's config file (its `service:` map already read).
  const config::ParamReader& config() const { return *config_; }
  const std::string& config_path() const { return config_path_; }
  /// Directory of the config file: relative paths in it are resolved against this.
  std::string config_dir() const {
    const size_t s = config_path_.rfind('/');
    return s == std::string::npos ? "." : config_path_.substr(0, s);
  }
  const VehicleParams& vehicle() const { return vehicle_; }
  const std::string& vehicle_path() const { return vehicle_path_; }
  transport::Participant& participant() { return *participant_; }
  HealthReport& health() { return health_; }
  /// True once SIGINT/SIGTERM arrived or a node asked to stop.
  bool stop_requested() const { return stop_->load(); }
  /// A node ends the service (e.g. a finite replay is done); exit_code 0 = success.
  void RequestStop(int exit_code = 0);
  int exit_code() const { return exit_code_.load(); }

 private:
  friend int RunService(int, char**, const struct ServiceInfo&,
                        const std::function<std::unique_ptr<class Node>(Context&)>&);
  std::string name_;
  std::string config_path_, vehicle_path_;
  std::unique_ptr<config::ParamReader> config_;
  VehicleParams vehicle_;
  std::unique_ptr<transport::Participant> participant_;
  HealthReport health_;
  std::atomic<bool>* stop_ = nullptr;
  std::atomic<int> exit_code_{0};
};

/// A service's work. Spin() is called in a loop on the main thread until stop; it must block for
/// at most ~50 ms per call (wait on a condition variable or a poll with timeout), because the
/// watchdog is pinged between calls: a Spin() that hangs stops the pings, and systemd restarts us.
class Node {
 public:
  virtual ~Node() = default;
  virtual void Spin() = 0;
  /// Called before each heartbeat: put rates/counters into ctx.health().
  virtual void UpdateHealth(int64_t now_ns) {}
};

/// Reads and validates every key of the node (throws config::ConfigError naming the key) without
/// touching the bus, sockets or devices: --print-config runs it instead of the node.
using ConfigCheck = std::function<void(const Context&)>;

struct ServiceInfo {
  std::string name;         ///< "radar_driver", "imu_can_reader", "lidar_bridge", "fusion_smoother", "supervisor"
  std::string description;  ///< one line for --help
  ConfigCheck check_config; ///< required: --print-config refuses to print what it did not check
};

using NodeFactory = std::function<std::unique_ptr<Node>(Context&)>;

/// Runs a service to completion; returns the process exit code.
int RunService(int argc, char** argv, const ServiceInfo& info, const NodeFactory& factory);

/// Fills the common header fields of a message (publish time now, frame, seq).
template <typename Header>
void FillHeader(Header& h, int64_t stamp_ns, uint32_t seq, const char* frame_id) {
  h.stamp_ns(stamp_ns);
  h.publish_stamp_ns(transport::HostNowNs());
  h.seq(seq);
  h.frame_id(frame_id);
}

}  // namespace roamer::service
