// Beam sources of the radar driver (no DDS): the TCP stream input with good, garbage, corrupt
// and truncated records, and the beam-file source's order, range and pacing.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "beam_source.h"
#include "roamer/formats/beam_file.h"
#include "roamer/radar/synthetic_beam.h"

namespace roamer::radar_driver {
namespace {

RadarWaveform Wf() {
  RadarWaveform wf;
  wf.n_range = 16;
  wf.n_doppler = 32;
  return wf;
}

RadarBeam Beam(uint32_t seq, int64_t stamp) {
  RadarBeam b;
  radar::SynthesizeBeam(Wf(), radar::SyntheticBeamSpec{}, 0.0, 0.0, stamp, seq, seq, &b);
  return b;
}

void SendAll(int fd, const std::vector<uint8_t>& bytes) {
  size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
    ASSERT_GT(n, 0);
    off += static_cast<size_t>(n);
  }
}

TEST(TcpBeamSource, DecodesGoodRecordsAndCountsBadOnes) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kTcp;
  p.tcp_port = 0;  // any free loopback port
  auto src = TcpBeamSource::Open(p, Wf());
  ASSERT_TRUE(src) << src.reason;
  const int port = (*src)->port();
  ASSERT_GT(port, 0);

  std::thread client([port] {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(formats::EncodeBeamRecord(Beam(1, 100), &bytes));
    for (int i = 0; i < 100; ++i) bytes.push_back(static_cast<uint8_t>(i * 7));  // garbage
    ASSERT_TRUE(formats::EncodeBeamRecord(Beam(2, 200), &bytes));
    std::vector<uint8_t> corrupt;
    ASSERT_TRUE(formats::EncodeBeamRecord(Beam(3, 300), &corrupt));
    corrupt[500] ^= 0x01;
    bytes.insert(bytes.end(), corrupt.begin(), corrupt.end());
    ASSERT_TRUE(formats::EncodeBeamRecord(Beam(4, 400), &bytes));
    std::vector<uint8_t> partial;
    ASSERT_TRUE(formats::EncodeBeamRecord(Beam(5, 500), &partial));
    partial.resize(partial.size() / 2);
    bytes.insert(bytes.end(), partial.begin(), partial.end());
    // Send in odd-sized chunks so records straddle reads.
    for (size_t off = 0; off < bytes.size(); off += 777) {
      SendAll(fd, std::vector<uint8_t>(bytes.begin() + off,
                                       bytes.begin() + std::min(bytes.size(), off + 777)));
    }
    ::close(fd);
  });

  std::vector<uint32_t> seqs;
  std::vector<std::string> drops;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline && seqs.size() + drops.size() < 6) {
    RadarBeam b;
    std::string why;
    const PollResult r = (*src)->Poll(&b, 20, &why);
    if (r == PollResult::kBeam) seqs.push_back(b.seq);
    if (r == PollResult::kDropped) drops.push_back(why);
  }
  client.join();
  EXPECT_EQ(seqs, (std::vector<uint32_t>{1, 2, 4}));
  ASSERT_EQ(drops.size(), 3u);
  EXPECT_NE(drops[0].find("resynchronising"), std::string::npos) << drops[0];
  EXPECT_NE(drops[1].find("checksum"), std::string::npos) << drops[1];
  EXPECT_NE(drops[2].find("truncated"), std::string::npos) << drops[2];
}

int Connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Polls the source until `done` holds (bounded); collects beams and drops on the way.
template <typename Done>
bool PollUntil(TcpBeamSource& src, Done done, std::vector<uint32_t>* seqs, std::vector<std::string>* drops,
               double timeout_s = 10.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    RadarBeam b;
    std::string why;
    const PollResult r = src.Poll(&b, 20, &why);
    if (r == PollResult::kBeam && seqs) seqs->push_back(b.seq);
    if (r == PollResult::kDropped && drops) drops->push_back(why);
  }
  return done();
}

// GIVEN a stream with a record whose length prefix says 160 MB WHEN it is read THEN that record
// alone is dropped (the prefix is not the configured record size) and the beams after it arrive.
TEST(TcpBeamSource, CorruptLengthPrefixCostsThatRecordOnly) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kTcp;
  p.tcp_port = 0;
  auto src = TcpBeamSource::Open(p, Wf());
  ASSERT_TRUE(src) << src.reason;
  const int fd = Connect((*src)->port());
  ASSERT_GE(fd, 0);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(formats::EncodeBeamRecord(Beam(1, 100), &bytes));
  std::vector<uint8_t> bad;
  ASSERT_TRUE(formats::EncodeBeamRecord(Beam(2, 200), &bad));
  const uint32_t huge = 160u * 1000u * 1000u;  // a multiple of 4 within the format's own bound
  std::memcpy(bad.data() + 4, &huge, 4);
  bytes.insert(bytes.end(), bad.begin(), bad.end());
  ASSERT_TRUE(formats::EncodeBeamRecord(Beam(3, 300), &bytes));
  ASSERT_TRUE(formats::EncodeBeamRecord(Beam(4, 400), &bytes));
  SendAll(fd, bytes);
  std::vector<uint32_t> seqs;
  std::vector<std::string> drops;
  EXPECT_TRUE(PollUntil(**src, [&] { return seqs.size() >= 3; }, &seqs, &drops));
  ::close(fd);
  EXPECT_EQ(seqs, (std::vector<uint32_t>{1, 3, 4}));
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_NE(drops[0].find("record_bytes 160000000, expected"), std::string::npos) << drops[0];
}

// GIVEN one connected client that sends nothing WHEN a second client connects THEN the second is
// told "busy" and closed without waiting; the silent one is disconnected after the idle timeout,
// and the next client is served.
TEST(TcpBeamSource, RefusesASecondClientAndDropsAnIdleOne) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kTcp;
  p.tcp_port = 0;
  p.tcp_idle_timeout_s = 0.3;
  auto src = TcpBeamSource::Open(p, Wf());
  ASSERT_TRUE(src) << src.reason;
  TcpBeamSource& s = **src;
  const int idle = Connect(s.port());
  ASSERT_GE(idle, 0);
  ASSERT_TRUE(PollUntil(s, [&] { return s.counters().clients_accepted == 1; }, nullptr, nullptr));
  const int second = Connect(s.port());
  ASSERT_GE(second, 0);
  ASSERT_TRUE(PollUntil(s, [&] { return s.counters().clients_refused == 1; }, nullptr, nullptr));
  timeval tv{5, 0};
  ::setsockopt(second, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  char reply[256] = {};
  const ssize_t n = ::recv(second, reply, sizeof(reply) - 1, 0);
  ASSERT_GT(n, 0);
  EXPECT_NE(std::string(reply).find("busy, one client at a time"), std::string::npos) << reply;
  ::close(second);
  ASSERT_TRUE(PollUntil(s, [&] { return s.counters().idle_disconnects == 1; }, nullptr, nullptr));
  ::close(idle);
  const int next = Connect(s.port());
  ASSERT_GE(next, 0);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(formats::EncodeBeamRecord(Beam(7, 700), &bytes));
  SendAll(next, bytes);
  std::vector<uint32_t> seqs;
  EXPECT_TRUE(PollUntil(s, [&] { return !seqs.empty(); }, &seqs, nullptr));
  ::close(next);
  EXPECT_EQ(seqs, (std::vector<uint32_t>{7}));
  EXPECT_EQ(s.counters().clients_accepted, 2u);
}

// GIVEN a driver listening on a port WHEN a second one binds the same port THEN it fails with a
// clear reason (SO_REUSEADDR does not share a live listener).
TEST(TcpBeamSource, SecondListenerOnThePortIsRefused) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kTcp;
  p.tcp_port = 0;
  auto first = TcpBeamSource::Open(p, Wf());
  ASSERT_TRUE(first) << first.reason;
  p.tcp_port = (*first)->port();
  auto second = TcpBeamSource::Open(p, Wf());
  ASSERT_FALSE(second);
  EXPECT_NE(second.reason.find("Address already in use"), std::string::npos) << second.reason;
}

TEST(FileBeamSource, ReportsTheHeaderWaveform) {
  const std::string path = std::string(ROAMER_BINARY_DIR) + "/test_beam_sources_wf.rbeam";
  RadarWaveform wf = Wf();
  wf.doppler_res_mps = 0.2;
  {
    formats::BeamFileWriter w;
    ASSERT_TRUE(w.Open(path, wf));
    ASSERT_TRUE(w.Write(Beam(0, 1)));
    ASSERT_TRUE(w.Close());
  }
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kBeamFile;
  p.beam_file = path;
  auto src = FileBeamSource::Open(p);
  ASSERT_TRUE(src) << src.reason;
  EXPECT_DOUBLE_EQ((*src)->waveform().doppler_res_mps, 0.2);
  EXPECT_EQ((*src)->waveform().n_range, wf.n_range);
}

TEST(TcpBeamSource, RefusesABadBindAddress) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kTcp;
  p.tcp_bind_address = "not-an-address";
  EXPECT_FALSE(TcpBeamSource::Open(p, Wf()));
}

TEST(FileBeamSource, ReplaysTheRangeInOrderThenEnds) {
  const std::string path = std::string(ROAMER_BINARY_DIR) + "/test_beam_sources.rbeam";
  {
    formats::BeamFileWriter w;
    ASSERT_TRUE(w.Open(path, Wf()));
    for (uint32_t i = 0; i < 6; ++i) ASSERT_TRUE(w.Write(Beam(i, 1'000'000'000 + i * 10'000'000)));
    ASSERT_TRUE(w.Close());
  }
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kBeamFile;
  p.beam_file = path;
  p.start_beam = 1;
  p.max_beams = 4;
  p.rate_factor = 1.0;  // real time: 10 ms between beams
  auto src = OpenBeamSource(p, Wf());
  ASSERT_TRUE(src) << src.reason;
  std::vector<uint32_t> seqs;
  int waits = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 1000; ++i) {
    RadarBeam b;
    std::string why;
    const PollResult r = (*src)->Poll(&b, 2, &why);
    if (r == PollResult::kBeam) seqs.push_back(b.seq);
    if (r == PollResult::kWait) ++waits;
    if (r == PollResult::kEnd) break;
  }
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(seqs, (std::vector<uint32_t>{1, 2, 3, 4}));
  EXPECT_GT(waits, 0);            // it did pace
  EXPECT_GE(elapsed_ms, 29.0);    // 3 gaps of 10 ms at least (lower bound only)
  p.beam_file = path + ".missing";
  const auto missing = OpenBeamSource(p, Wf());
  EXPECT_FALSE(missing);
  EXPECT_NE(missing.reason.find(".missing"), std::string::npos);
}

}  // namespace
}  // namespace roamer::radar_driver

namespace roamer::radar_driver {
namespace {

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A replay resumed mid-drive (a restarted radar driver) anchors the drive time it resumes at: with
// start_at = now + 10 s, anchor 100 s and rate 2, the beam at 120 s is due 10 + 20/2 = 20 s from
// now. (The due time is computed, not waited for: no timing flakiness beyond the call itself.)
TEST(Pacer, AnchorsTheResumedDriveTime) {
  const int64_t s = 1'000'000'000;
  Pacer anchored(2.0, UnixNow() + 10.0, 100 * s);
  EXPECT_NEAR(anchored.MsUntilDue(120 * s), 20000.0, 200.0);
  EXPECT_NEAR(anchored.MsUntilDue(100 * s), 10000.0, 200.0);
  // Without an anchor the first beam asked about is due at start_at: the bug a restarted driver
  // had (it ran ahead by its whole offset when given the drive's start time).
  Pacer first(2.0, UnixNow() + 10.0);
  EXPECT_NEAR(first.MsUntilDue(120 * s), 10000.0, 200.0);
  EXPECT_NEAR(first.MsUntilDue(130 * s), 15000.0, 200.0);
  // Unpaced replays are always due.
  Pacer unpaced(0.0, UnixNow() + 10.0, 100 * s);
  EXPECT_LE(unpaced.MsUntilDue(120 * s), 0.0);
}

}  // namespace
}  // namespace roamer::radar_driver
