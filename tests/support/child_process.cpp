#include <algorithm>
#include "roamer/testing/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace roamer::test {

ChildProcess::ChildProcess(std::vector<std::string> argv, std::map<std::string, std::string> env,
                           std::string log_path)
    : log_path_(std::move(log_path)) {
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    ::setpgid(0, 0);
    // Die with the test runner even if it is SIGKILLed.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::_Exit(127);
  }
  ::setpgid(pid_, pid_);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) Stop(2.0);
}

bool ChildProcess::Running() {
  if (reaped_) return false;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return false;
  }
  return true;
}

void ChildProcess::Signal(int sig) {
  if (!reaped_) ::kill(-pid_, sig);
}

int ChildProcess::Wait(double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (Running()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status_;
}

int ChildProcess::Stop(double grace_s) {
  if (reaped_) return status_;
  Signal(SIGCONT);  // a SIGSTOPped child cannot handle SIGTERM
  Signal(SIGTERM);
  if (Wait(grace_s) >= 0 || reaped_) return status_;
  Signal(SIGKILL);
  Wait(5.0);
  return status_;
}

std::string ChildProcess::ReadLog() const {
  std::ifstream in(log_path_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int TestDomainId(int base) { return base + static_cast<int>(::getpid() % 50); }

std::string BuildPath(const std::string& relative) {
#ifdef ROAMER_BINARY_DIR
  return std::string(ROAMER_BINARY_DIR) + "/" + relative;
#else
  return relative;
#endif
}

}  // namespace roamer::test

namespace roamer::test {

std::string ProfilesWithKeepAll(const std::string& out_path, const std::vector<std::string>& profiles,
                                bool transient_local) {
  std::ifstream in(std::string(ROAMER_DEPLOY_DIR) + "/profiles/roamer_profiles.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string& name : profiles) {
    const size_t at = xml.find("profile_name=\"" + name + "\"");
    if (at == std::string::npos) throw std::runtime_error("profile " + name + " not in roamer_profiles.xml");
    const std::string open_tag = "<historyQos>", close_tag = "</historyQos>";
    const size_t open = xml.find(open_tag, at), close = xml.find(close_tag, at);
    if (open == std::string::npos || close == std::string::npos || close < open)
      throw std::runtime_error("profile " + name + " has no historyQos");
    xml.replace(open, close + close_tag.size() - open, "<historyQos><kind>KEEP_ALL</kind></historyQos>");
    if (!transient_local) continue;
    // TRANSIENT_LOCAL on both ends: a writer sees its reader matched before that reader has
    // matched the writer, so the first samples could reach a VOLATILE reader too early to count.
    // With the writer's KEEP_ALL history kept for late joiners, none is lost whatever the order.
    const size_t end = std::min(xml.find("</data_writer>", at), xml.find("</data_reader>", at));
    const std::string vol = "<durability><kind>VOLATILE</kind></durability>";
    const std::string tl = "<durability><kind>TRANSIENT_LOCAL</kind></durability>";
    const size_t d = xml.find(vol, at), already = xml.find(tl, at);
    if (already != std::string::npos && already < end) continue;
    if (d != std::string::npos && d < end) {
      xml.replace(d, vol.size(), tl);
    } else {
      const size_t qos = xml.find("<qos>", at);
      if (qos == std::string::npos || qos > end) throw std::runtime_error("profile " + name + " has no qos");
      xml.insert(qos + 5, tl);
    }
  }
  std::ofstream(out_path) << xml;
  return out_path;
}

}  // namespace roamer::test
