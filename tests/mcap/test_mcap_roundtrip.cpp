// Writer -> reader round trips: topics, counts, payload bytes, log-time order, several chunks.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "roamer/mcap/reader.h"
#include "test_util.h"

using namespace roamer::mcap;

namespace {

std::vector<uint8_t> Payload(uint32_t channel, uint32_t i) {
  // Variable length, content derived from (channel, i) so a mix-up shows.
  std::vector<uint8_t> p(4 + (i * 7 + channel) % 300);
  for (size_t k = 0; k < p.size(); ++k) p[k] = static_cast<uint8_t>(channel * 31 + i * 13 + k);
  return p;
}

}  // namespace

TEST(McapRoundTrip, ManyMessagesOverSeveralChunksComeBackInLogTimeOrder) {
  std::vector<uint8_t> bytes;
  WriterOptions o;
  o.chunk_size_bytes = 4096;  // force many chunks
  auto w = test::MemoryWriter(&bytes, o);
  ASSERT_TRUE(w);
  const uint16_t s_imu = *w->AddSchema("roamer::msg::Imu", "omgidl", "struct Imu {};");
  const uint16_t s_state = *w->AddSchema("roamer::msg::State", "omgidl", "struct State {};");
  EXPECT_EQ(*w->AddSchema("roamer::msg::Imu", "omgidl", "struct Imu {};"), s_imu);  // dedup
  const uint16_t c_imu = *w->AddChannel(s_imu, "roamer/imu", "cdr", {{"qos", "sensor"}});
  const uint16_t c_state = *w->AddChannel(s_state, "roamer/state", "cdr");
  const uint16_t c_unused = *w->AddChannel(s_state, "roamer/state_smoothed", "cdr");

  // IMU at 400 Hz, state at 100 Hz with log times that arrive slightly out of order (two DDS
  // listener threads): the reader must sort by log time.
  const uint64_t t0 = 1'700'000'000'000'000'000ull;
  std::vector<std::tuple<uint64_t, uint16_t, uint32_t>> written;
  for (uint32_t i = 0; i < 2000; ++i) {
    const uint64_t t = t0 + i * 2'500'000ull;
    auto p = Payload(c_imu, i);
    OutgoingMessage m{c_imu, i, t, t - 1000, p.data(), p.size()};
    ASSERT_TRUE(w->WriteMessage(m));
    written.emplace_back(t, c_imu, i);
    if (i % 4 == 3) {
      const uint64_t ts = t - 3'000'000ull;  // earlier than the last IMU message
      auto q = Payload(c_state, i);
      OutgoingMessage s{c_state, i / 4, ts, ts - 500, q.data(), q.size()};
      ASSERT_TRUE(w->WriteMessage(s));
      written.emplace_back(ts, c_state, i);
    }
  }
  EXPECT_EQ(w->message_count(), 2500u);
  ASSERT_TRUE(w->Close());

  auto r = McapReader::FromBytes(bytes);
  ASSERT_TRUE(r) << r.reason;
  EXPECT_TRUE(r->has_summary());
  EXPECT_GT(r->chunk_count(), 10u);
  EXPECT_EQ(r->profile(), "");
  ASSERT_EQ(r->schemas().size(), 2u);
  EXPECT_EQ(r->schemas().at(s_imu).name, "roamer::msg::Imu");
  EXPECT_EQ(r->schemas().at(s_imu).encoding, "omgidl");
  EXPECT_EQ(r->schemas().at(s_state).data, "struct State {};");
  ASSERT_EQ(r->channels().size(), 3u);
  EXPECT_EQ(r->channels().at(c_imu).metadata.at("qos"), "sensor");

  const auto topics = r->Topics();
  ASSERT_EQ(topics.size(), 3u);
  EXPECT_EQ(topics[c_imu].topic, "roamer/imu");
  EXPECT_EQ(topics[c_imu].schema_name, "roamer::msg::Imu");
  EXPECT_EQ(topics[c_imu].message_count, 2000u);
  EXPECT_EQ(topics[c_imu].first_log_time_ns, t0);
  EXPECT_EQ(topics[c_imu].last_log_time_ns, t0 + 1999 * 2'500'000ull);
  EXPECT_EQ(topics[c_state].message_count, 500u);
  EXPECT_EQ(topics[c_unused].message_count, 0u);

  // Expected order: stable sort of the written sequence by log time.
  std::stable_sort(written.begin(), written.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  ASSERT_EQ(r->messages().size(), written.size());
  for (size_t k = 0; k < written.size(); ++k) {
    const MessageView& m = r->messages()[k];
    const auto& [t, ch, i] = written[k];
    ASSERT_EQ(m.log_time_ns, t) << k;
    ASSERT_EQ(m.channel_id, ch) << k;
    const auto p = Payload(ch, i);
    ASSERT_EQ(m.size, p.size()) << k;
    ASSERT_TRUE(std::equal(p.begin(), p.end(), m.data)) << k;
    ASSERT_EQ(m.publish_time_ns, t - (ch == c_imu ? 1000 : 500));
  }
}

TEST(McapRoundTrip, FileWriterAndReader) {
  const std::string path = std::string(ROAMER_BINARY_DIR) + "/test_mcap_roundtrip.mcap";
  {
    auto w = McapWriter::OpenFile(path);
    ASSERT_TRUE(w) << w.reason;
    const uint16_t ch = *(*w)->AddChannel(0, "raw", "x-bytes");
    const uint8_t data[3] = {1, 2, 3};
    ASSERT_TRUE((*w)->WriteMessage({ch, 0, 10, 10, data, 3}));
    ASSERT_TRUE((*w)->FlushChunk());
    ASSERT_TRUE((*w)->WriteMessage({ch, 1, 20, 20, data, 2}));
    ASSERT_TRUE((*w)->Close());
  }
  auto r = McapReader::Open(path);
  ASSERT_TRUE(r) << r.reason;
  EXPECT_EQ(r->chunk_count(), 2u);
  ASSERT_EQ(r->messages().size(), 2u);
  EXPECT_EQ(r->messages()[1].size, 2u);
  std::remove(path.c_str());
}

TEST(McapRoundTrip, WriterRejectsMisuse) {
  std::vector<uint8_t> bytes;
  auto w = test::MemoryWriter(&bytes);
  EXPECT_FALSE(w->AddChannel(5, "t", "cdr"));               // unknown schema
  EXPECT_FALSE(w->WriteMessage({3, 0, 0, 0, nullptr, 0}));  // unknown channel
  const uint16_t ch = *w->AddChannel(0, "t", "cdr");
  EXPECT_FALSE(w->WriteMessage({ch, 0, 0, 0, nullptr, 4}));  // null data with size
  ASSERT_TRUE(w->Close());
  EXPECT_FALSE(w->WriteMessage({ch, 0, 0, 0, nullptr, 0}));  // after close
  WriterOptions bad;
  bad.chunk_size_bytes = 0;
  EXPECT_FALSE(McapWriter::Open(std::make_unique<VectorSink>(&bytes), bad));
  EXPECT_FALSE(McapWriter::OpenFile("/nonexistent-dir/x.mcap"));
}

TEST(McapRoundTrip, MissingFileIsAClearError) {
  auto r = McapReader::Open("/nonexistent-dir/x.mcap");
  ASSERT_FALSE(r);
  EXPECT_NE(r.reason.find("cannot open"), std::string::npos) << r.reason;
}
