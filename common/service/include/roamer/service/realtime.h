#pragma once
// Real-time policy of a service's threads: scheduling policy, priority, nice value and CPU
// affinity per thread role, and whether the process locks its memory. No DDS here: the service
// skeleton decides which thread plays which role (service.cpp), this file only parses, validates
// and applies.
//
// Roles. A service has two kinds of threads:
//   dds   the threads Fast DDS creates with the participant: the UDP receive threads (whose
//         listener callbacks run the smoother's IMU → State output path and every other topic's
//         reader callback), the timed-event thread (heartbeats, ACKNACKs, deadlines) and its log
//         thread. Fast DDS 2.9 has no per-thread settings (ThreadSettings came with 2.10), and a
//         thread created by pthread_create inherits its creator's policy, priority, nice value and
//         affinity, so the skeleton gives the main thread this role while it creates the
//         participant, and every Fast DDS thread starts with it.
//   main  the node's Spin() loop and the heartbeat: the IMU reader's CAN loop, the smoother's
//         solver, the radar DSP, the LiDAR source, the supervisor's state machines, logging.
// Threads a node creates itself inherit `main`.
//
// Config (optional `service.realtime:` map; every key optional, unknown keys are errors):
//   lock_memory: false            mlockall(MCL_CURRENT | MCL_FUTURE)
//   dds:  {policy: fifo, priority: 55, cpus: [0, 1]}
//   main: {policy: other, priority: 0, nice: 5, cpus: []}
// policy other|fifo|rr; priority 1..99 for fifo/rr and 0 for other; nice -20..19 (other only:
// the kernel ignores it for fifo/rr; absent: leave it, e.g. to the unit's Nice=); cpus: CPU numbers
// (empty: leave the affinity alone). What a thread already has is not set again, so a sandbox that
// filters the scheduling system calls (the units' SystemCallFilter=~@resources) only matters to a
// service that changes something.
//
// Not permitted (no CAP_SYS_NICE and RLIMIT_RTPRIO below the priority; no CAP_IPC_LOCK and a
// finite RLIMIT_MEMLOCK): one plain log line and the thread keeps its policy; the service runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "roamer/config/param_reader.h"
#include "roamer/core/param_table.h"

namespace roamer::service {

enum class SchedPolicy { kOther, kFifo, kRr };

}  // namespace roamer::service

namespace roamer {
template <>
struct EnumNames<service::SchedPolicy> {
  static constexpr std::pair<service::SchedPolicy, const char*> kValues[] = {
      {service::SchedPolicy::kOther, "other"}, {service::SchedPolicy::kFifo, "fifo"}, {service::SchedPolicy::kRr, "rr"}};
};
}  // namespace roamer

namespace roamer::service {

struct ThreadPolicy {
  SchedPolicy policy = SchedPolicy::kOther;
  int priority = 0;       ///< SCHED_FIFO/RR priority 1..99; 0 for SCHED_OTHER
  std::optional<int> nice;  ///< SCHED_OTHER nice value -20..19; unset = leave it (e.g. systemd's Nice=)
  std::vector<int> cpus;  ///< CPU affinity; empty = unchanged
};

struct RealtimeParams {
  bool lock_memory = false;
  ThreadPolicy dds;
  ThreadPolicy main;
  /// Why the params are invalid, empty if valid.
  std::string Validate() const;
};

/// The scalar keys of `service.realtime` (relative to it): lock_memory and, per role, policy,
/// priority and nice. The roles' `cpus` are YAML lists, read apart by LoadRealtimeParams.
const ParamTable<RealtimeParams>& RealtimeParamTable();

/// Reads the optional `realtime` map of `service` (ParamReader rooted at `service:`); throws
/// config::ConfigError naming the key for a bad value.
RealtimeParams LoadRealtimeParams(const config::ParamReader& service);

/// "0-3,6" → {0,1,2,3,6}; false with a reason for a malformed list (used for ROAMER_CPU_AFFINITY).
bool ParseCpuList(const std::string& text, std::vector<int>* cpus, std::string* why);

const char* PolicyName(SchedPolicy p);

/// Result of applying a policy to the calling thread; `applied` false means the thread kept what
/// it had, and `message` says why in one line (EPERM: which capability or limit is missing).
struct ApplyResult {
  bool applied = true;
  std::string message;
};

/// Applies `p` to the calling thread (pthread_setschedparam, setpriority on the thread id,
/// pthread_setaffinity_np), each only where the thread differs. Each part that fails is reported;
/// the others still apply.
[[nodiscard]] ApplyResult ApplyToCurrentThread(const ThreadPolicy& p);

/// mlockall(MCL_CURRENT | MCL_FUTURE), only when it cannot make later allocations fail: the
/// process has CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK (MCL_FUTURE under a finite limit turns
/// every allocation past it into ENOMEM).
[[nodiscard]] ApplyResult LockMemory();

/// Ids of the calling process' threads (/proc/self/task).
std::vector<int> ThreadIds();

/// "tid 123 SCHED_FIFO 55 nice 0 cpus 0-1" for one thread of this process.
std::string DescribeThread(int tid);

}  // namespace roamer::service
