#pragma once
// A child process for integration tests: started in its own process group, output to a log file,
// and killed (SIGTERM, then SIGKILL) when the object goes out of scope — also when an assertion
// fails and the test unwinds. Every test that starts a service must hold it in one of these.
#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

namespace roamer::test {

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv and extra environment variables; stdout+stderr → log_path.
  ChildProcess(std::vector<std::string> argv, std::map<std::string, std::string> env, std::string log_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool Running();
  /// Sends a signal to the whole process group.
  void Signal(int sig);
  /// Waits up to timeout_s for exit; returns the exit status (WEXITSTATUS, or 128+signal), −1 on timeout.
  int Wait(double timeout_s);
  /// SIGTERM, wait up to grace_s, then SIGKILL; returns the exit status.
  int Stop(double grace_s = 5.0);  // as the units' TimeoutStopSec
  const std::string& log_path() const { return log_path_; }
  std::string ReadLog() const;

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string log_path_;
};

/// A DDS domain id for a test: base + (pid % 50), so parallel test binaries do not collide.
int TestDomainId(int base);

/// Writes a copy of the project's Fast DDS profiles to `out_path` in which each named profile
/// keeps all samples (KEEP_ALL), and returns the path (throws if a profile is missing). The
/// shipped KEEP_LAST depths are real-time choices: a reliable KEEP_LAST writer overwrites
/// unacknowledged samples once its history is full, so a reader starved by a loaded machine loses
/// the oldest. A test that asserts every sample of a fast replay arrives gives the replay's writer
/// and its own reader KEEP_ALL, so the outcome does not depend on the machine's load.
/// `transient_local` also makes them TRANSIENT_LOCAL, for a test whose writer starts publishing as
/// soon as it sees the reader (a writer cannot see whether the reader has matched it yet).
std::string ProfilesWithKeepAll(const std::string& out_path, const std::vector<std::string>& profiles,
                                bool transient_local = false);

/// Path of a built executable under the build tree (e.g. "services/radar_driver/roamer_radar_driver").
std::string BuildPath(const std::string& relative);

}  // namespace roamer::test
