// Integration: roamer_record and `roamer_mcap replay` as real processes on a private DDS domain.
// GIVEN a fixture recording of all seven topics
// WHEN it is replayed onto the domain while roamer_record records it, and the recorder gets SIGINT
// THEN the new file is complete (footer, summary) and holds, per topic, the same messages with
//      byte-identical CDR payloads, the same sequence numbers and publish times (sample stamps).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "roamer/mcap/reader.h"
#include "roamer/testing/child_process.h"

extern char** environ;

namespace {

const std::string kBin = ROAMER_BINARY_DIR;

pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

int Wait(pid_t pid, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

struct Msg {
  uint32_t seq;
  uint64_t publish_time;
  std::vector<uint8_t> cdr;
  bool operator==(const Msg& o) const {
    return seq == o.seq && publish_time == o.publish_time && cdr == o.cdr;
  }
};

std::map<std::string, std::vector<Msg>> ByTopic(const roamer::mcap::McapReader& r) {
  std::map<std::string, std::vector<Msg>> out;
  for (const auto& m : r.messages())
    out[r.channels().at(m.channel_id).topic].push_back(
        {m.sequence, m.publish_time_ns, std::vector<uint8_t>(m.data, m.data + m.size)});
  // Order within a topic by the sample stamp: one writer per topic, but keep the test about
  // content, not delivery order.
  for (auto& [t, v] : out)
    std::stable_sort(v.begin(), v.end(),
                     [](const Msg& a, const Msg& b) { return a.publish_time < b.publish_time; });
  return out;
}

}  // namespace

TEST(RecordReplay, ReplayedFixtureIsRecordedByteForByte) {
  const std::string dir = kBin + "/tests/mcap/record_replay";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const std::string fixture = dir + "/fixture.mcap", recorded = dir + "/recorded.mcap";
  std::remove(recorded.c_str());
  ASSERT_EQ(Wait(Spawn({kBin + "/tests/mcap/mcap_fixture", fixture, dir + "/expected.json"}), 30),
            0);
  const std::string domain = std::to_string(100 + getpid() % 100);
  // KEEP_ALL + TRANSIENT_LOCAL on every topic: a replay writer sees the recorder's reader matched
  // before that reader has matched the writer; a VOLATILE reader would drop what was written in
  // between. Durable history makes the order of discovery irrelevant, so nothing here is timing.
  std::vector<std::string> qos;
  for (const char* t : {"imu", "radar", "lidar", "state", "status", "health", "state_backup", "estimator_status"})
    for (const char* side : {"_writer", "_reader"}) qos.push_back(std::string(t) + side);
  const std::string profiles =
      roamer::test::ProfilesWithKeepAll(dir + "/profiles.xml", qos, /*transient_local=*/true);

  const pid_t rec = Spawn({kBin + "/tools/record/roamer_record", "--domain", domain, "--out",
                           recorded, "--duration", "60", "--profiles", profiles});
  ASSERT_GT(rec, 0);
  const int replay = Wait(Spawn({kBin + "/tools/record/roamer_mcap", "replay", fixture, "--domain",
                                 domain, "--rate", "0.1", "--wait-subscribers", "10", "--profiles", profiles}),
                          60);
  // The replay exits after every reliable writer was acknowledged by the recorder's readers, and a
  // reader acknowledges a sample only after its listener (which writes the MCAP record) has run.
  kill(rec, SIGINT);
  const int rec_rc = Wait(rec, 20);
  ASSERT_EQ(replay, 0);
  ASSERT_EQ(rec_rc, 0) << "roamer_record did not stop cleanly on SIGINT";

  auto want = roamer::mcap::McapReader::Open(fixture);
  auto got = roamer::mcap::McapReader::Open(recorded);  // strict: footer and summary present
  ASSERT_TRUE(want) << want.reason;
  ASSERT_TRUE(got) << got.reason;
  EXPECT_TRUE(got->has_summary());
  for (const auto& [id, ch] : got->channels()) {
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(got->schemas().at(ch.schema_id).encoding, "omgidl");
  }
  const auto a = ByTopic(*want), b = ByTopic(*got);
  ASSERT_EQ(a.size(), 7u);
  for (const auto& [topic, msgs] : a) {
    ASSERT_TRUE(b.count(topic)) << topic << " not recorded";
    ASSERT_EQ(b.at(topic).size(), msgs.size()) << topic;
    for (size_t k = 0; k < msgs.size(); ++k)
      EXPECT_TRUE(b.at(topic)[k] == msgs[k]) << topic << " #" << k;
  }
}
