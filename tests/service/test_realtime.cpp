// service.realtime: the config block (round trip, every bad value named), the CPU list of
// ROAMER_CPU_AFFINITY, and applying a policy to a thread: where permitted it takes effect (read
// back from the kernel), where not (an unprivileged child) it is refused with a reason and the
// thread keeps what it had.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <thread>

#include "roamer/config/param_reader.h"
#include "roamer/service/realtime.h"

namespace roamer::service {
namespace {

config::ParamReader Service(const std::string& yaml) {
  static std::vector<config::ParamReader> keep;  // Child() shares the root's state
  keep.push_back(config::ParamReader::FromString(yaml, "test.yaml"));
  return keep.back().Child("service");
}

std::string ErrorOf(const std::string& yaml) {
  try {
    const config::ParamReader s = Service(yaml);
    LoadRealtimeParams(s);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RealtimeParams, GivenTheFullBlockWhenLoadedThenEveryValueRoundTrips) {
  const auto root = config::ParamReader::FromString(
      "service:\n  realtime:\n    lock_memory: true\n"
      "    dds: {policy: fifo, priority: 55, cpus: [1]}\n"
      "    main: {policy: other, priority: 0, nice: 5, cpus: [0, 1]}\n",
      "test.yaml");
  const RealtimeParams p = LoadRealtimeParams(root.Child("service"));
  EXPECT_TRUE(p.lock_memory);
  EXPECT_EQ(p.dds.policy, SchedPolicy::kFifo);
  EXPECT_EQ(p.dds.priority, 55);
  EXPECT_FALSE(p.dds.nice.has_value());
  EXPECT_EQ(p.dds.cpus, std::vector<int>({1}));
  EXPECT_EQ(p.main.policy, SchedPolicy::kOther);
  EXPECT_EQ(p.main.nice, 5);
  EXPECT_EQ(p.main.cpus, std::vector<int>({0, 1}));
  EXPECT_EQ(p.Validate(), "");
  EXPECT_NO_THROW(root.Finish());
}

TEST(RealtimeParams, GivenNoBlockWhenLoadedThenThreadsAreLeftAlone) {
  const RealtimeParams p = LoadRealtimeParams(Service("service:\n  domain_id: 0\n"));
  EXPECT_FALSE(p.lock_memory);
  EXPECT_EQ(p.dds.policy, SchedPolicy::kOther);
  EXPECT_TRUE(p.dds.cpus.empty());
  EXPECT_FALSE(p.main.nice.has_value());
}

TEST(RealtimeParams, GivenBadValuesWhenLoadedThenTheErrorNamesTheKey) {
  const std::string head = "service:\n  realtime:\n";
  EXPECT_NE(ErrorOf(head + "    dds: {policy: deadline}\n").find("service.realtime.dds.policy"), std::string::npos);
  EXPECT_NE(ErrorOf(head + "    dds: {policy: fifo, priority: 0}\n").find("service.realtime.dds.priority"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "    main: {policy: rr, priority: 100}\n").find("service.realtime.main.priority"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "    main: {policy: other, priority: 3}\n").find("service.realtime.main.priority"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "    main: {nice: 20}\n").find("service.realtime.main.nice"), std::string::npos);
  EXPECT_NE(ErrorOf(head + "    main: {policy: fifo, priority: 10, nice: -3}\n").find("service.realtime.main.nice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "    dds: {cpus: [-1]}\n").find("service.realtime.dds.cpus"), std::string::npos);
  EXPECT_NE(ErrorOf(head + "    dds: {cpus: [0.5]}\n").find("service.realtime.dds.cpus"), std::string::npos);
  EXPECT_NE(ErrorOf(head + "    lock_memory: maybe\n").find("service.realtime.lock_memory"), std::string::npos);
}

TEST(RealtimeParams, GivenAnUnknownKeyWhenFinishedThenItIsReported) {
  const auto root = config::ParamReader::FromString("service:\n  realtime:\n    dds: {prio: 3}\n", "test.yaml");
  LoadRealtimeParams(root.Child("service"));
  try {
    root.Finish();
    FAIL() << "unknown key accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("service.realtime.dds.prio"), std::string::npos) << e.what();
  }
}

TEST(CpuList, GivenListsAndRangesWhenParsedThenCpusAreExpanded) {
  std::vector<int> cpus;
  std::string why;
  ASSERT_TRUE(ParseCpuList("0-2, 5", &cpus, &why)) << why;
  EXPECT_EQ(cpus, std::vector<int>({0, 1, 2, 5}));
  for (const char* bad : {"", "a", "3-1", "1,,2", "-1", "1-", "99999"}) {
    EXPECT_FALSE(ParseCpuList(bad, &cpus, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

bool Privileged() {
  rlimit rl{};
  ::getrlimit(RLIMIT_RTPRIO, &rl);
  return ::geteuid() == 0 || rl.rlim_cur >= 10;
}

TEST(ApplyToCurrentThread, GivenAPermittedFifoPolicyWhenAppliedThenTheKernelReportsIt) {
  if (!Privileged()) GTEST_SKIP() << "needs root or RLIMIT_RTPRIO >= 10";
  // A thread of its own, so the test's main thread is never left at SCHED_FIFO.
  std::thread t([] {
    ThreadPolicy p;
    p.policy = SchedPolicy::kFifo;
    p.priority = 10;
    p.cpus = {0};
    const ApplyResult r = ApplyToCurrentThread(p);
    EXPECT_TRUE(r.applied) << r.message;
    EXPECT_EQ(::sched_getscheduler(0), SCHED_FIFO);
    sched_param sp{};
    ::sched_getparam(0, &sp);
    EXPECT_EQ(sp.sched_priority, 10);
    cpu_set_t set;
    ASSERT_EQ(::sched_getaffinity(0, sizeof(set), &set), 0);
    EXPECT_EQ(CPU_COUNT(&set), 1);
    EXPECT_TRUE(CPU_ISSET(0, &set));
    const int tid = static_cast<int>(::syscall(SYS_gettid));
    EXPECT_NE(DescribeThread(tid).find("SCHED_FIFO 10 cpus 0"), std::string::npos) << DescribeThread(tid);
    // And back down: SCHED_OTHER with a nice value, as the skeleton's main role does.
    ThreadPolicy other;
    other.nice = 3;
    const ApplyResult r2 = ApplyToCurrentThread(other);
    EXPECT_TRUE(r2.applied) << r2.message;
    EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER);
    EXPECT_EQ(::getpriority(PRIO_PROCESS, static_cast<id_t>(tid)), 3);
  });
  t.join();
}

TEST(ApplyToCurrentThread, GivenNoPrivilegeWhenFifoIsAskedThenItIsRefusedWithAReasonAndTheThreadKeepsItsPolicy) {
  if (::geteuid() != 0) GTEST_SKIP() << "drops to an unprivileged user: needs root to start from";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // No capabilities and RLIMIT_RTPRIO 0: what a unit without LimitRTPRIO= gives.
    rlimit zero{0, 0};
    if (::setrlimit(RLIMIT_RTPRIO, &zero) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(10);
    ThreadPolicy p;
    p.policy = SchedPolicy::kFifo;
    p.priority = 20;
    const ApplyResult r = ApplyToCurrentThread(p);
    if (r.applied) ::_exit(11);
    if (r.message.find("not permitted") == std::string::npos || r.message.find("RLIMIT_RTPRIO 0") == std::string::npos)
      ::_exit(12);
    if (::sched_getscheduler(0) != SCHED_OTHER) ::_exit(13);
    // What the thread already has is not set again: no system call, so no refusal.
    if (!ApplyToCurrentThread(ThreadPolicy{}).applied) ::_exit(14);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10 set-up, 11 applied, 12 reason, 13 policy changed, 14 no-op refused";
}

TEST(LockMemory, GivenAFiniteLimitAndNoCapabilityWhenAskedThenItDeclinesInsteadOfBreakingAllocations) {
  if (::geteuid() != 0) GTEST_SKIP() << "drops to an unprivileged user: needs root to start from";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    rlimit small{1 << 20, 1 << 20};
    if (::setrlimit(RLIMIT_MEMLOCK, &small) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(10);
    const ApplyResult r = LockMemory();
    if (r.applied) ::_exit(11);
    if (r.message.find("RLIMIT_MEMLOCK 1024 kB") == std::string::npos) ::_exit(12);
    std::vector<char> big(64 << 20, 1);  // allocations still work
    ::_exit(big[12345] == 1 ? 0 : 13);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10 set-up, 11 locked, 12 reason, 13 allocation";
}

}  // namespace
}  // namespace roamer::service
