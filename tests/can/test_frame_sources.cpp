// Frame sources: candump replay (bad lines counted with line numbers, start offset, pacing, end of
// stream) and SocketCAN (filters; a live test that skips where the kernel has no AF_CAN).
#include <gtest/gtest.h>
#include <linux/can.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>

#include "roamer/can/candump_replay_source.h"
#include "roamer/can/socketcan_source.h"

namespace roamer::can {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::vector<TimedFrame> ReadAll(CandumpReplaySource& src, ReadResult* last = nullptr) {
  std::vector<TimedFrame> out;
  for (int i = 0; i < 10000; ++i) {
    const ReadResult r = src.Read(&out, 100);
    if (r.outcome == ReadOutcome::kEndOfStream || r.outcome == ReadOutcome::kFatal) {
      if (last) *last = r;
      break;
    }
  }
  return out;
}

TEST(CandumpReplay, BadLinesAreCountedAndReportedWithLineNumbers) {
  const std::string path = WriteTemp("replay_bad.candump",
                                     "(1.000000) can0 005#00000019\n"
                                     "garbage\n"
                                     "\n"
                                     "(1.000100) can0 034#0000FF0009CF\n"
                                     "(1.000200) can0 800#00\n"
                                     "(1.000300) can0 20000040#0000000000000000\n"
                                     "(1.000400) can0 034#0000FF00");  // truncated, no newline
  CandumpReplayParams p;
  p.path = path;
  p.rate_factor = 0.0;
  CandumpReplaySource src(p);
  const auto frames = ReadAll(src);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[1].frame.id, 0x034u);
  EXPECT_EQ(src.counters().parse_errors, 2u);
  EXPECT_EQ(src.counters().error_frames, 1u);
  EXPECT_EQ(src.counters().bus_off, 1u);
  EXPECT_EQ(src.lines(), 7u);
  const auto msgs = src.TakeMessages();
  ASSERT_EQ(msgs.size(), 2u);
  EXPECT_NE(msgs[0].find(path + ":2: expected '('"), std::string::npos) << msgs[0];
  EXPECT_NE(msgs[1].find(path + ":5: id '800' exceeds 11 bits"), std::string::npos) << msgs[1];
}

TEST(CandumpReplay, MissingFileIsFatalWithTheName) {
  CandumpReplayParams p;
  p.path = "/nonexistent/imu.candump";
  CandumpReplaySource src(p);
  std::vector<TimedFrame> out;
  const ReadResult r = src.Read(&out, 10);
  EXPECT_EQ(r.outcome, ReadOutcome::kFatal);
  EXPECT_NE(r.reason.find("/nonexistent/imu.candump"), std::string::npos);
}

std::string SteadyLog(int n, double period_s) {
  std::string s;
  for (int k = 0; k < n; ++k) {
    TimedFrame f;
    f.stamp_ns = 1'000'000'000LL + static_cast<int64_t>(k * period_s * 1e9);
    char line[64];
    std::snprintf(line, sizeof(line), "(%010lld.%06lld) can0 005#%08X\n",
                  static_cast<long long>(f.stamp_ns / 1'000'000'000),
                  static_cast<long long>(f.stamp_ns % 1'000'000'000 / 1000), k);
    s += line;
  }
  return s;
}

TEST(CandumpReplay, StartOffsetSkipsTheBeginning) {
  CandumpReplayParams p;
  p.path = WriteTemp("replay_offset.candump", SteadyLog(100, 0.01));  // 1 s
  p.rate_factor = 0.0;
  p.start_offset_s = 0.5;
  CandumpReplaySource src(p);
  const auto frames = ReadAll(src);
  ASSERT_EQ(frames.size(), 50u);
  EXPECT_EQ(frames.front().stamp_ns, 1'500'000'000LL);
  // And a stretch: 0.2 s of log from +0.5 s.
  p.duration_s = 0.2;
  CandumpReplaySource part(p);
  const auto stretch = ReadAll(part);
  ASSERT_EQ(stretch.size(), 20u);
  EXPECT_EQ(stretch.back().stamp_ns, 1'690'000'000LL);
}

TEST(CandumpReplay, PacedReplayIsNeverFasterThanTheRateFactor) {
  // 0.3 s of log at rate 3 cannot finish in less than 0.1 s (an upper bound would be a timing
  // test of the machine, so only the deterministic lower bound is checked).
  CandumpReplayParams p;
  p.path = WriteTemp("replay_paced.candump", SteadyLog(31, 0.01));
  p.rate_factor = 3.0;
  CandumpReplaySource src(p);
  const auto t0 = std::chrono::steady_clock::now();
  const auto frames = ReadAll(src);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(frames.size(), 31u);
  EXPECT_GE(elapsed_s, 0.3 / 3.0 - 1e-3);
  // Logged stamps are kept.
  EXPECT_EQ(frames.back().stamp_ns, 1'300'000'000LL);
}

TEST(CandumpReplay, RestampShiftsAllFramesByOneConstant) {
  CandumpReplayParams p;
  p.path = WriteTemp("replay_restamp.candump", SteadyLog(10, 0.01));
  p.rate_factor = 0.0;
  p.restamp_to_now = true;
  CandumpReplaySource src(p);
  const auto frames = ReadAll(src);
  ASSERT_EQ(frames.size(), 10u);
  EXPECT_GT(frames[0].stamp_ns, 1'600'000'000'000'000'000LL);  // "now", not 1970
  EXPECT_EQ(frames[9].stamp_ns - frames[0].stamp_ns, 90'000'000);
}

TEST(CandumpReplay, TimeoutReturnsWhenTheNextFrameIsNotDue) {
  CandumpReplayParams p;
  p.path = WriteTemp("replay_timeout.candump", SteadyLog(2, 10.0));  // frames 10 s apart
  p.rate_factor = 1.0;
  CandumpReplaySource src(p);
  std::vector<TimedFrame> out;
  EXPECT_EQ(src.Read(&out, 50).outcome, ReadOutcome::kFrames);
  EXPECT_EQ(src.Read(&out, 50).outcome, ReadOutcome::kTimeout);
  EXPECT_EQ(out.size(), 1u);
}

TEST(SocketCan, FiltersMatchIdLengthAndDataFramesExactly) {
  SocketCanParams p;
  p.ids = {0x005, 0x034};
  auto f = BuildRawFilters(p);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[1].can_id, 0x034u);
  EXPECT_EQ(f[1].can_mask, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  // The kernel passes a frame if (rx_id & mask) == (can_id & mask): check what would pass.
  auto passes = [&](uint32_t rx_id) {
    for (const RawFilter& r : f) {
      if ((rx_id & r.can_mask) == (r.can_id & r.can_mask)) return true;
    }
    return false;
  };
  EXPECT_TRUE(passes(0x034));
  EXPECT_FALSE(passes(0x034 | CAN_EFF_FLAG));  // 29-bit 0x34
  EXPECT_FALSE(passes(0x034 | CAN_RTR_FLAG));  // remote request
  EXPECT_FALSE(passes(0x035));
  p.extended_ids = true;
  p.ids = {0x18FF0034};
  f = BuildRawFilters(p);
  EXPECT_TRUE(passes(0x18FF0034 | CAN_EFF_FLAG));
  EXPECT_FALSE(passes(0x18FF0034 & CAN_SFF_MASK));
}

TEST(SocketCan, ParamsValidate) {
  SocketCanParams p;
  EXPECT_TRUE(p.Validate().ok);
  p.interface = "";
  EXPECT_FALSE(p.Validate().ok);
  p.interface = "can0";
  p.ids = {0x800};
  EXPECT_NE(p.Validate().reason.find("out of range"), std::string::npos);
}

TEST(SocketCan, LiveLoopbackOnVcan) {
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT) {
      // The source must report the same, as a fatal read with the reason.
      SocketCanSource src(SocketCanParams{});
      std::vector<TimedFrame> out;
      const ReadResult r = src.Read(&out, 10);
      EXPECT_EQ(r.outcome, ReadOutcome::kFatal);
      EXPECT_NE(r.reason.find("EAFNOSUPPORT"), std::string::npos) << r.reason;
      GTEST_SKIP() << "socket(AF_CAN) fails with EAFNOSUPPORT: this kernel has no SocketCAN";
    }
    GTEST_SKIP() << "socket(AF_CAN) fails: " << std::strerror(e);
  }
  ::close(probe);
  if (if_nametoindex("vcan0") == 0)
    GTEST_SKIP() << "no vcan0 interface (modprobe vcan; ip link add vcan0 type vcan)";
  // Send on vcan0 through a second raw socket and receive through the source (loopback).
  SocketCanParams p;
  p.interface = "vcan0";
  p.ids = {0x034};
  SocketCanSource src(p);
  ASSERT_TRUE(src.Open().ok);
  const int tx = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(tx, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex("vcan0"));
  ASSERT_EQ(bind(tx, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  can_frame other{};
  other.can_id = 0x035;
  other.can_dlc = 1;
  ASSERT_EQ(write(tx, &other, sizeof(other)), static_cast<ssize_t>(sizeof(other)));
  can_frame cf{};
  cf.can_id = 0x034;
  cf.can_dlc = 6;
  const uint8_t payload[6] = {0x00, 0x00, 0xFF, 0x00, 0x09, 0xCF};
  std::memcpy(cf.data, payload, 6);
  ASSERT_EQ(write(tx, &cf, sizeof(cf)), static_cast<ssize_t>(sizeof(cf)));
  ::close(tx);
  std::vector<TimedFrame> out;
  for (int i = 0; i < 20 && out.empty(); ++i) src.Read(&out, 50);
  ASSERT_EQ(out.size(), 1u);  // 0x035 filtered by the kernel
  EXPECT_EQ(out[0].frame.id, 0x034u);
  EXPECT_EQ(out[0].frame.len, 6);
  EXPECT_GT(out[0].stamp_ns, 0);
}

}  // namespace
}  // namespace roamer::can
