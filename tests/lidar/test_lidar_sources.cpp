// Pose sources: TUM file replay (timing with an injected clock, malformed lines) and UDP on
// 127.0.0.1 with an ephemeral port (malformed datagrams). No DDS.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "roamer/core/time.h"
#include "roamer/lidar/chain.h"
#include "roamer/lidar/datagram.h"
#include "roamer/lidar/tum_file_source.h"
#include "roamer/lidar/udp_source.h"

namespace roamer::lidar {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A fake clock: sleeping advances time instantly, and every sleep is recorded.
struct FakeClock {
  int64_t now = 5'000'000'000;
  std::vector<int64_t> sleeps;
  ReplayClock Make() {
    ReplayClock c;
    c.now_ns = [this] { return now; };
    c.sleep_ns = [this](int64_t ns) {
      if (ns > 0) {
        now += ns;
        sleeps.push_back(ns);
      }
    };
    return c;
  }
};

const char* kGoodFile =
    "# t x y z qx qy qz qw\n"
    "100.0 0 0 0 0 0 0 1\n"
    "\n"
    "100.1 1 0 0 0 0 0 1\n"
    "100.2 2 0 0 0 0 0 1\n"
    "100.3 3 0 0 0 0 0 1\n";

TEST(TumFileSource, AsFastAsPossibleReadsEveryPoseWithoutWaiting) {
  FakeClock clock;
  LidarFileSourceParams p;
  p.path = WriteFile("afap.tum", kGoodFile);
  p.mode = ReplayMode::kAsFastAsPossible;
  auto src = TumFileSource::Open(p, clock.Make());
  ASSERT_TRUE(src) << src.reason;
  LidarPoseSample s;
  std::vector<double> xs;
  while ((*src)->Next(&s, 100) == PollStatus::kPose) xs.push_back(s.p_odom_lidar_m.x());
  EXPECT_EQ(xs, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ((*src)->Next(&s, 100), PollStatus::kEnd);
  EXPECT_TRUE(clock.sleeps.empty());
  EXPECT_EQ((*src)->stats().poses, 4u);
  EXPECT_FALSE(s.has_seq);
}

TEST(TumFileSource, RealTimeRateFactorLatencyAndStartOffset) {
  FakeClock clock;
  LidarFileSourceParams p;
  p.path = WriteFile("rt.tum", kGoodFile);
  p.mode = ReplayMode::kRate;
  p.rate_factor = 2.0;
  p.start_offset_s = 0.1;     // skip the pose at 100.0
  p.output_latency_s = 0.02;  // each pose 20 ms (recorded time) after its sample time
  auto src = TumFileSource::Open(p, clock.Make());
  ASSERT_TRUE(src) << src.reason;
  const int64_t start = clock.now;
  LidarPoseSample s;
  std::vector<int64_t> released;
  std::vector<int64_t> stamps;
  while ((*src)->Next(&s, 1000) == PollStatus::kPose) {
    released.push_back(clock.now - start);
    stamps.push_back(s.stamp_ns);
  }
  // Due at (t − 100.1 + 0.02) / 2 after the start: 10, 60, 110 ms. Stamps are not changed.
  EXPECT_EQ(released, (std::vector<int64_t>{10'000'000, 60'000'000, 110'000'000}));
  EXPECT_EQ(stamps.front(), SecondsToNs(100.1));
}

TEST(TumFileSource, TimeoutReturnsWhileWaiting) {
  FakeClock clock;
  LidarFileSourceParams p;
  p.path = WriteFile("slow.tum", "0.0 0 0 0 0 0 0 1\n10.0 1 0 0 0 0 0 1\n");
  auto src = TumFileSource::Open(p, clock.Make());
  ASSERT_TRUE(src);
  LidarPoseSample s;
  ASSERT_EQ((*src)->Next(&s, 100), PollStatus::kPose);
  int timeouts = 0;
  PollStatus st;
  while ((st = (*src)->Next(&s, 100)) == PollStatus::kTimeout) ++timeouts;
  EXPECT_EQ(st, PollStatus::kPose);
  EXPECT_EQ(timeouts, 99);  // 10 s in 100 ms slices, the last one sleeps only the remainder
  EXPECT_EQ(s.stamp_ns, SecondsToNs(10.0));
}

TEST(TumFileSource, StartAtUnixTimeAnchorsTheTimeLine) {
  FakeClock clock;
  LidarFileSourceParams p;
  p.path = WriteFile("anchor.tum", kGoodFile);
  p.start_at_unix_s = 7.0;  // first pose due at host time 7 s; the fake clock reads 5 s
  auto src = TumFileSource::Open(p, clock.Make());
  ASSERT_TRUE(src);
  LidarPoseSample s;
  ASSERT_EQ((*src)->Next(&s, 5000), PollStatus::kPose);
  EXPECT_EQ(clock.now, SecondsToNs(7.0));
  ASSERT_EQ((*src)->Next(&s, 5000), PollStatus::kPose);
  EXPECT_EQ(clock.now, SecondsToNs(7.1));
}

// Replays a file as fast as possible; returns the x of every pose and counts the rejections.
std::vector<double> ReplayXs(const std::string& name, const std::string& text, SourceStats* stats) {
  FakeClock clock;
  LidarFileSourceParams p;
  p.path = WriteFile(name, text);
  p.mode = ReplayMode::kAsFastAsPossible;
  auto src = TumFileSource::Open(p, clock.Make());
  EXPECT_TRUE(src) << src.reason;
  std::vector<double> xs;
  if (!src) return xs;
  LidarPoseSample s;
  PollStatus st;
  for (int guard = 0; guard < 1000 && (st = (*src)->Next(&s, 0)) != PollStatus::kEnd; ++guard) {
    EXPECT_NE(st, PollStatus::kError);
    if (st == PollStatus::kPose) xs.push_back(s.p_odom_lidar_m.x());
  }
  *stats = (*src)->stats();
  return xs;
}

// GIVEN a file whose first line is stamped an hour after the rest WHEN it is replayed THEN that
// line alone is rejected (counted by reason, naming its line) and every later pose replays.
TEST(TumFileSource, FirstLineInTheFutureCostsThatLineOnly) {
  SourceStats stats;
  const auto xs = ReplayXs("future.tum",
                           "3700.0 9 0 0 0 0 0 1\n"
                           "100.0 0 0 0 0 0 0 1\n"
                           "100.1 1 0 0 0 0 0 1\n"
                           "100.2 2 0 0 0 0 0 1\n",
                           &stats);
  EXPECT_EQ(xs, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(stats.rejected.at("stamp_ahead_of_successor"), 1u);
  EXPECT_EQ(stats.rejected_total(), 1u);
  EXPECT_NE(stats.last_error.find("future.tum:1:"), std::string::npos) << stats.last_error;
}

// GIVEN a line that goes back in time (or repeats a stamp) WHEN replayed THEN it is rejected as
// non-monotonic and the poses around it replay in order.
TEST(TumFileSource, BackwardAndRepeatedStampsAreRejected) {
  SourceStats stats;
  const auto xs = ReplayXs("backward.tum",
                           "100.0 0 0 0 0 0 0 1\n"
                           "100.1 1 0 0 0 0 0 1\n"
                           "50.0 8 0 0 0 0 0 1\n"
                           "100.2 2 0 0 0 0 0 1\n"
                           "100.2 7 0 0 0 0 0 1\n"
                           "100.3 3 0 0 0 0 0 1\n"
                           "1e300 6 0 0 0 0 0 1\n",
                           &stats);
  EXPECT_EQ(xs, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(stats.rejected.at("non_monotonic_stamp"), 2u);
  EXPECT_EQ(stats.rejected.at("stamp_out_of_range"), 1u);  // beyond int64 nanoseconds
}

TEST(TumFileSource, MalformedLinesAreRejectedAndCounted) {
  FakeClock clock;
  LidarFileSourceParams p;
  p.path = WriteFile("bad.tum",
                     "1.0 0 0 0 0 0 0 1\n"
                     "1.1 1 0 0 0 0 0\n"      // 7 fields
                     "1.2 abc 0 0 0 0 0 1\n"  // not a number
                     "1.3 3 0 0 0 0 0 1 9\n"  // 9 fields
                     "1.4 nan 0 0 0 0 0 1\n"  // NaN
                     "1.5 5 0 0 0 0 0 1.2\n"  // non-unit quaternion
                     "-1.6 6 0 0 0 0 0 1\n"   // negative time
                     "1.7 7 0 0 0 0 0 1\n"
                     "1.8 8 0 0 0 0 0");  // truncated last line, no newline
  p.mode = ReplayMode::kAsFastAsPossible;
  auto src = TumFileSource::Open(p, clock.Make());
  ASSERT_TRUE(src);
  LidarPoseSample s;
  int poses = 0, rejected = 0;
  PollStatus st;
  while ((st = (*src)->Next(&s, 0)) != PollStatus::kEnd) {
    ASSERT_NE(st, PollStatus::kError);
    if (st == PollStatus::kPose) ++poses;
    if (st == PollStatus::kRejected) ++rejected;
  }
  EXPECT_EQ(poses, 2);
  EXPECT_EQ(rejected, 7);
  const SourceStats& stats = (*src)->stats();
  EXPECT_EQ(stats.inputs, 9u);
  EXPECT_EQ(stats.rejected.at("malformed_line"), 5u);
  EXPECT_EQ(stats.rejected.at("non_finite"), 1u);
  EXPECT_EQ(stats.rejected.at("non_unit_quaternion"), 1u);
  EXPECT_NE(stats.last_error.find("bad.tum:9"), std::string::npos) << stats.last_error;
}

TEST(TumFileSource, MissingFileAndBadParamsAreErrors) {
  LidarFileSourceParams p;
  p.path = "/nonexistent/x.tum";
  auto r = TumFileSource::Open(p);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("cannot open"), std::string::npos);
  p.mode = ReplayMode::kRate;
  p.rate_factor = 0.0;
  EXPECT_NE(TumFileSource::Open(p).reason.find("rate_factor"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------

class UdpSender {
 public:
  explicit UdpSender(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    addr_.sin_family = AF_INET;
    addr_.sin_port = htons(static_cast<uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &addr_.sin_addr);
  }
  ~UdpSender() { ::close(fd_); }
  void Send(const std::vector<uint8_t>& d) {
    ASSERT_EQ(
        ::sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&addr_), sizeof addr_),
        static_cast<ssize_t>(d.size()));
  }

 private:
  int fd_;
  sockaddr_in addr_{};
};

LidarPoseSample Pose(uint32_t seq, double x) {
  LidarPoseSample s;
  s.seq = seq;
  s.stamp_ns = SecondsToNs(10.0 + 0.1 * seq);
  s.p_odom_lidar_m = Vec3(x, 0, 0);
  return s;
}

TEST(UdpPoseSource, GoodAndMalformedDatagramsOnLoopback) {
  LidarUdpSourceParams p;
  p.port = 0;  // ephemeral
  auto src = UdpPoseSource::Open(p);
  ASSERT_TRUE(src) << src.reason;
  UdpPoseSource& udp = **src;
  ASSERT_GT(udp.bound_port(), 0);
  UdpSender tx(udp.bound_port());

  tx.Send(EncodeLidarDatagram(Pose(0, 0.0)));
  std::vector<uint8_t> bad_crc = EncodeLidarDatagram(Pose(1, 1.0));
  bad_crc[30] ^= 0x40;
  tx.Send(bad_crc);
  tx.Send({1, 2, 3});                         // runt
  tx.Send(std::vector<uint8_t>(1400, 0xAB));  // oversized
  std::vector<uint8_t> truncated = EncodeLidarDatagram(Pose(2, 2.0));
  truncated.resize(60);
  tx.Send(truncated);
  tx.Send(EncodeLidarDatagram(Pose(3, 3.0)));

  LidarOdometryChain chain(LidarChainParams{});
  std::vector<double> xs;
  int rejected = 0;
  for (int i = 0; i < 50 && xs.size() + rejected < 6; ++i) {
    LidarPoseSample s;
    const PollStatus st = udp.Next(&s, 200);
    ASSERT_NE(st, PollStatus::kError) << udp.stats().last_error;
    if (st == PollStatus::kRejected) ++rejected;
    if (st == PollStatus::kPose) {
      xs.push_back(s.p_odom_lidar_m.x());
      chain.Push(s);
    }
  }
  EXPECT_EQ(xs, (std::vector<double>{0.0, 3.0}));
  EXPECT_EQ(rejected, 4);
  const SourceStats& st = udp.stats();
  EXPECT_EQ(st.inputs, 6u);
  EXPECT_EQ(st.rejected.at("bad_crc"), 1u);
  EXPECT_EQ(st.rejected.at("wrong_size"), 3u);
  // The chain saw sequence 0 then 3: a factor, with two sequence numbers missing.
  EXPECT_EQ(chain.counters().factors, 1u);
  EXPECT_EQ(chain.counters().sequence_gaps, 2u);
  // Nothing more: a timeout, not a hang.
  LidarPoseSample s;
  EXPECT_EQ(udp.Next(&s, 50), PollStatus::kTimeout);
}

TEST(UdpPoseSource, BadAddressAndBusyPortAreClearErrors) {
  LidarUdpSourceParams p;
  p.bind_address = "localhost";  // must be a numeric IPv4 address
  auto r = UdpPoseSource::Open(p);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("bind_address"), std::string::npos);
  p.bind_address = "192.0.2.77";  // TEST-NET-1: not an address of this host
  p.port = 0;
  r = UdpPoseSource::Open(p);
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("bind"), std::string::npos);
}

// GIVEN a bridge bound to a UDP port WHEN a second one binds the same port THEN the second fails
// with a clear error (no address reuse: two bridges never split the datagrams unnoticed).
TEST(UdpPoseSource, SecondBridgeOnThePortIsRefused) {
  LidarUdpSourceParams p;
  p.port = 0;
  auto first = UdpPoseSource::Open(p);
  ASSERT_TRUE(first) << first.reason;
  p.port = (*first)->bound_port();
  auto second = UdpPoseSource::Open(p);
  ASSERT_FALSE(second);
  EXPECT_NE(second.reason.find("Address already in use"), std::string::npos) << second.reason;
  EXPECT_NE(second.reason.find("another LiDAR bridge"), std::string::npos) << second.reason;
}

}  // namespace
}  // namespace roamer::lidar
