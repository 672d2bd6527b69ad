#include "roamer/service/realtime.h"

#include "roamer/config/param_table_yaml.h"

#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

namespace roamer::service {
namespace {

int Tid() { return static_cast<int>(::syscall(SYS_gettid)); }

int ToNative(SchedPolicy p) {
  switch (p) {
    case SchedPolicy::kFifo: return SCHED_FIFO;
    case SchedPolicy::kRr: return SCHED_RR;
    case SchedPolicy::kOther: break;
  }
  return SCHED_OTHER;
}

/// The first invalid field of `p`: {key, why}; key empty if valid.
std::pair<std::string, std::string> CheckPolicy(const ThreadPolicy& p) {
  if (p.policy == SchedPolicy::kOther) {
    if (p.priority != 0) return {"priority", "must be 0 for policy other (use nice)"};
  } else if (p.priority < 1 || p.priority > 99) {
    return {"priority", std::string("must be in [1, 99] for policy ") + PolicyName(p.policy)};
  }
  if (p.nice && (*p.nice < -20 || *p.nice > 19)) return {"nice", "must be in [-20, 19]"};
  if (p.policy != SchedPolicy::kOther && p.nice)
    return {"nice", "only applies to policy other (the kernel ignores it for fifo/rr)"};
  for (int c : p.cpus)
    if (c < 0 || c >= CPU_SETSIZE)
      return {"cpus", "CPU " + std::to_string(c) + " outside [0, " + std::to_string(CPU_SETSIZE - 1) + "]"};
  return {};
}

/// `nice` may be absent (leave the thread's nice value alone) or an integer.
struct NiceCodec {
  static std::string Format(const std::optional<int>& v) { return v ? std::to_string(*v) : "none"; }
  static bool Parse(const std::string& text, std::optional<int>* v) {
    if (text == "none") {
      v->reset();
      return true;
    }
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || errno != 0 || *end != '\0' || n < -20 || n > 19) return false;
    *v = static_cast<int>(n);
    return true;
  }
  static const char* Choices() { return "none, -20 .. 19"; }
  static const char* Expected() { return "none or an integer in [-20, 19]"; }
};

const ParamTable<ThreadPolicy>& ThreadPolicyParamTable() {
  using P = ThreadPolicy;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, policy, "policy", "", Range::Any(), "scheduling policy (fifo/rr need CAP_SYS_NICE or RLIMIT_RTPRIO)"),
      ROAMER_PARAM(P, priority, "priority", "", Range::Closed(0, 99), "1..99 for fifo/rr, 0 for other"),
      ROAMER_PARAM_CODEC(P, nice, "nice", "", "policy other only; none: leave it (e.g. to the unit's Nice=)", NiceCodec),
  };
  return t;
}

void LoadCpus(const config::ParamReader& rt, const std::string& role, ThreadPolicy* p) {
  if (!rt.Has(role) || !rt.Child(role).Has("cpus")) return;
  const config::ParamReader r = rt.Child(role);
  std::vector<double> cpus;
  r.Get("cpus", &cpus);
  p->cpus.clear();
  for (double c : cpus) {
    if (c != std::floor(c) || c < 0 || c >= CPU_SETSIZE)
      r.Fail("cpus", "expected CPU numbers in [0, " + std::to_string(CPU_SETSIZE - 1) + "]");
    p->cpus.push_back(static_cast<int>(c));
  }
}

}  // namespace

const ParamTable<RealtimeParams>& RealtimeParamTable() {
  using P = RealtimeParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM(P, lock_memory, "lock_memory", "", Range::Any(), "mlockall(MCL_CURRENT | MCL_FUTURE) where permitted (CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK)"),
    };
    AppendNested(&rows, ThreadPolicyParamTable(), "dds.", "dds.", [](P& p) -> ThreadPolicy& { return p.dds; });
    AppendNested(&rows, ThreadPolicyParamTable(), "main.", "main.", [](P& p) -> ThreadPolicy& { return p.main; });
    return rows;
  }();
  return t;
}

namespace {

/// Effective capability `bit` of this process (/proc/self/status CapEff).
bool HasCapability(int bit) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("CapEff:", 0) == 0) {
      const unsigned long long caps = std::strtoull(line.c_str() + 7, nullptr, 16);
      return (caps >> bit) & 1ull;
    }
  }
  return false;
}

constexpr int kCapIpcLock = 14;
constexpr int kCapSysNice = 23;

std::string CpuListText(const cpu_set_t& set) {
  std::string out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    int e = c;
    while (e + 1 < CPU_SETSIZE && CPU_ISSET(e + 1, &set)) ++e;
    out += (out.empty() ? "" : ",") + std::to_string(c) + (e > c ? "-" + std::to_string(e) : "");
    c = e;
  }
  return out;
}

}  // namespace

const char* PolicyName(SchedPolicy p) { return EnumName(p); }

std::string RealtimeParams::Validate() const {
  if (const auto [key, why] = CheckPolicy(dds); !key.empty()) return "dds." + key + ": " + why;
  if (const auto [key, why] = CheckPolicy(main); !key.empty()) return "main." + key + ": " + why;
  return "";
}

RealtimeParams LoadRealtimeParams(const config::ParamReader& service) {
  RealtimeParams p;
  if (!service.Has("realtime")) return p;
  const config::ParamReader rt = service.Child("realtime");
  config::LoadTable(rt, RealtimeParamTable(), &p);
  LoadCpus(rt, "dds", &p.dds);
  LoadCpus(rt, "main", &p.main);
  for (const auto& [role, policy] : {std::pair<const char*, const ThreadPolicy*>{"dds", &p.dds}, {"main", &p.main}}) {
    if (const auto [key, why] = CheckPolicy(*policy); !key.empty()) rt.Fail(std::string(role) + "." + key, why);
  }
  return p;
}

bool ParseCpuList(const std::string& text, std::vector<int>* cpus, std::string* why) {
  cpus->clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) { *why = "empty entry in '" + text + "'"; return false; }
    item = item.substr(b, e - b + 1);
    const size_t dash = item.find('-');
    char* end = nullptr;
    const long lo = std::strtol(item.c_str(), &end, 10);
    long hi = lo;
    if (dash != std::string::npos) {
      if (end != item.c_str() + dash) { *why = "bad range '" + item + "'"; return false; }
      hi = std::strtol(item.c_str() + dash + 1, &end, 10);
    }
    if (end == item.c_str() || *end != '\0' || lo < 0 || hi < lo || hi >= CPU_SETSIZE) {
      *why = "bad CPU or range '" + item + "' (CPU numbers 0.." + std::to_string(CPU_SETSIZE - 1) + ", a-b with a <= b)";
      return false;
    }
    for (long c = lo; c <= hi; ++c) cpus->push_back(static_cast<int>(c));
  }
  if (cpus->empty()) { *why = "no CPU in '" + text + "'"; return false; }
  return true;
}

ApplyResult ApplyToCurrentThread(const ThreadPolicy& p) {
  ApplyResult r;
  auto fail = [&r](const std::string& what) {
    r.applied = false;
    r.message += (r.message.empty() ? "" : "; ") + what;
  };
  sched_param sp{};
  sp.sched_priority = p.priority;
  int current_policy = -1;
  sched_param current{};
  const bool same = ::pthread_getschedparam(::pthread_self(), &current_policy, &current) == 0 &&
                    current_policy == ToNative(p.policy) && current.sched_priority == p.priority;
  if (const int e = same ? 0 : ::pthread_setschedparam(::pthread_self(), ToNative(p.policy), &sp); e != 0) {
    std::string why = std::strerror(e);
    if (e == EPERM) {
      rlimit rl{};
      ::getrlimit(RLIMIT_RTPRIO, &rl);
      why = "not permitted: no CAP_SYS_NICE and RLIMIT_RTPRIO " +
            (rl.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(rl.rlim_cur)) +
            (HasCapability(kCapSysNice) ? "" : " (grant LimitRTPRIO= in the unit)");
    }
    fail(std::string("SCHED_") + (p.policy == SchedPolicy::kOther ? "OTHER" : p.policy == SchedPolicy::kFifo ? "FIFO" : "RR") +
         " " + std::to_string(p.priority) + ": " + why);
  }
  // The nice value is per thread on Linux (setpriority on the thread id), and only matters for
  // SCHED_OTHER threads; lowering it (a higher priority) needs CAP_SYS_NICE or RLIMIT_NICE.
  if (p.policy == SchedPolicy::kOther && p.nice) {
    errno = 0;
    const int now = ::getpriority(PRIO_PROCESS, static_cast<id_t>(Tid()));
    if (!(errno == 0 && now == *p.nice) && ::setpriority(PRIO_PROCESS, static_cast<id_t>(Tid()), *p.nice) != 0)
      fail("nice " + std::to_string(*p.nice) + ": " + std::strerror(errno));
  }
  if (!p.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : p.cpus) CPU_SET(c, &set);
    if (const int e = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set); e != 0)
      fail("CPU affinity " + CpuListText(set) + ": " + std::strerror(e) +
           (e == EINVAL ? " (none of those CPUs is online or allowed)" : ""));
  }
  return r;
}

ApplyResult LockMemory() {
  ApplyResult r;
  rlimit rl{};
  ::getrlimit(RLIMIT_MEMLOCK, &rl);
  if (!HasCapability(kCapIpcLock) && rl.rlim_cur != RLIM_INFINITY) {
    r.applied = false;
    r.message = "memory not locked: no CAP_IPC_LOCK and RLIMIT_MEMLOCK " + std::to_string(rl.rlim_cur / 1024) +
                " kB (MCL_FUTURE under a finite limit would make later allocations fail; grant LimitMEMLOCK=infinity)";
    return r;
  }
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    r.applied = false;
    r.message = std::string("mlockall: ") + std::strerror(errno);
  }
  return r;
}

std::vector<int> ThreadIds() {
  std::vector<int> out;
  if (DIR* d = ::opendir("/proc/self/task")) {
    while (const dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') out.push_back(std::atoi(e->d_name));
    ::closedir(d);
  }
  return out;
}

std::string DescribeThread(int tid) {
  const int pol = ::sched_getscheduler(tid);
  sched_param sp{};
  ::sched_getparam(tid, &sp);
  std::string s = "tid " + std::to_string(tid) + " ";
  s += pol == SCHED_FIFO ? "SCHED_FIFO " + std::to_string(sp.sched_priority)
       : pol == SCHED_RR ? "SCHED_RR " + std::to_string(sp.sched_priority)
       : pol == SCHED_OTHER ? "SCHED_OTHER nice " + std::to_string(::getpriority(PRIO_PROCESS, static_cast<id_t>(tid)))
                            : "policy " + std::to_string(pol);
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(tid, sizeof(set), &set) == 0) s += " cpus " + CpuListText(set);
  return s;
}

}  // namespace roamer::service
