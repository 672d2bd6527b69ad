// GIVEN a fake systemd notify socket WHEN a service built on the skeleton runs THEN it sends
// READY=1, then WATCHDOG=1 within the interval, STOPPING=1 on SIGTERM; and a hung main loop
// stops the WATCHDOG=1 pings (so systemd would restart it).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "roamer/testing/child_process.h"

using namespace roamer;

namespace {

class NotifySocket {
 public:
  NotifySocket() {
    path_ = std::string(ROAMER_BINARY_DIR) + "/notify_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) + ".sock";
    ::unlink(path_.c_str());
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) fd_ = -1;
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
    ::unlink(path_.c_str());
  }
  /// Messages received until `seconds` elapse; each with its arrival time (s since the call).
  std::vector<std::pair<double, std::string>> Collect(double seconds) {
    std::vector<std::pair<double, std::string>> out;
    const auto t0 = std::chrono::steady_clock::now();
    char buf[512];
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf - 1, 0);
      if (n > 0) {
        buf[n] = 0;
        out.emplace_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), buf);
      }
    }
    return out;
  }
  const std::string& path() const { return path_; }
  bool ok() const { return fd_ >= 0; }

 private:
  static inline int counter_ = 0;
  std::string path_;
  int fd_ = -1;
};

std::string WriteConfig(const std::string& extra) {
  const std::string path = std::string(ROAMER_BINARY_DIR) + "/test_service_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "service:\n  domain_id: 0\n  health_period_s: 0.5\n" << extra << "test:\n  value: 7\n";
  return path;
}

std::vector<std::string> Argv(const std::string& config, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {test::BuildPath("tests/service/roamer_test_service"), "--config", config,
                                "--vehicle", std::string(ROAMER_CONFIG_DIR) + "/vehicle.yaml"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::map<std::string, std::string> Env(const NotifySocket& s) {
  return {{"NOTIFY_SOCKET", s.path()},
          {"WATCHDOG_USEC", "300000"},
          {"ROAMER_DOMAIN_ID", std::to_string(test::TestDomainId(150))},
          {"ROAMER_PROFILES", ROAMER_DEPLOY_DIR "/profiles/roamer_profiles.xml"}};
}

int Count(const std::vector<std::pair<double, std::string>>& msgs, const std::string& what) {
  int n = 0;
  for (const auto& m : msgs) n += m.second.find(what) != std::string::npos;
  return n;
}

}  // namespace

TEST(ServiceNotify, ReadyThenWatchdogWithinIntervalThenStopping) {
  NotifySocket sock;
  ASSERT_TRUE(sock.ok());
  test::ChildProcess svc(Argv(WriteConfig("")), Env(sock), std::string(ROAMER_BINARY_DIR) + "/test_service_notify.log");
  auto msgs = sock.Collect(2.5);
  ASSERT_FALSE(msgs.empty()) << svc.ReadLog();
  EXPECT_EQ(msgs.front().second, "READY=1") << svc.ReadLog();
  // Pings after READY: at least one per 300 ms interval (the skeleton pings every third of it).
  std::vector<double> pings;
  for (const auto& m : msgs)
    if (m.second == "WATCHDOG=1") pings.push_back(m.first);
  ASSERT_GE(pings.size(), 5u);
  for (size_t i = 1; i < pings.size(); ++i) EXPECT_LT(pings[i] - pings[i - 1], 0.3);
  svc.Signal(SIGTERM);
  auto tail = sock.Collect(1.0);
  EXPECT_GE(Count(tail, "STOPPING=1"), 1);
  EXPECT_EQ(svc.Wait(5.0), 0) << svc.ReadLog();
}

TEST(ServiceNotify, HungLoopStopsWatchdogPings) {
  NotifySocket sock;
  ASSERT_TRUE(sock.ok());
  test::ChildProcess svc(Argv(WriteConfig(""), {"--fault-hang-after", "1.0"}), Env(sock),
                         std::string(ROAMER_BINARY_DIR) + "/test_service_hang.log");
  auto msgs = sock.Collect(3.0);
  double last_ping = -1.0;
  for (const auto& m : msgs)
    if (m.second == "WATCHDOG=1") last_ping = m.first;
  ASSERT_GT(last_ping, 0.0) << svc.ReadLog();
  // Pings stop around t = 1 s (plus start-up), long before the 3 s collection ends.
  EXPECT_LT(last_ping, 2.2);
  EXPECT_TRUE(svc.Running());
  EXPECT_EQ(svc.Stop(3.0), 0);
}

TEST(ServiceNotify, BadConfigExitsNonZeroWithOneClearLine) {
  NotifySocket sock;
  test::ChildProcess svc(Argv(WriteConfig(""), {"--set", "test.value=abc"}), Env(sock),
                         std::string(ROAMER_BINARY_DIR) + "/test_service_badcfg.log");
  EXPECT_EQ(svc.Wait(10.0), 1);
  EXPECT_NE(svc.ReadLog().find("key 'test.value': expected an integer, got 'abc'"), std::string::npos) << svc.ReadLog();
  test::ChildProcess svc2(Argv(WriteConfig("  unknown_key: 3\n")), Env(sock),
                          std::string(ROAMER_BINARY_DIR) + "/test_service_badcfg2.log");
  EXPECT_EQ(svc2.Wait(10.0), 1);
  EXPECT_NE(svc2.ReadLog().find("unknown key(s): service.unknown_key"), std::string::npos) << svc2.ReadLog();
}
