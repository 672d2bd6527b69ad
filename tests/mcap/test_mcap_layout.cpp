// The byte layout of a tiny file, computed by hand from the spec (https://mcap.dev/spec): record
// offsets, opcodes, lengths, the CRC ranges.
#include <gtest/gtest.h>

#include <cstring>

#include "roamer/mcap/crc32.h"
#include "roamer/mcap/format.h"
#include "roamer/mcap/reader.h"
#include "test_util.h"

using namespace roamer::mcap;
using roamer::mcap::test::Le;

TEST(McapCrc32, MatchesTheStandardCheckValue) {
  // The CRC-32/ISO-HDLC check value (zlib.crc32(b"123456789")).
  const char* s = "123456789";
  EXPECT_EQ(ComputeCrc32(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
  Crc32 inc;
  inc.Update(reinterpret_cast<const uint8_t*>(s), 4);
  inc.Update(reinterpret_cast<const uint8_t*>(s) + 4, 5);
  EXPECT_EQ(inc.Value(), 0xCBF43926u);
  EXPECT_EQ(ComputeCrc32(nullptr, 0), 0u);
}

TEST(McapLayout, TinyFileMatchesTheHandComputedLayout) {
  const std::vector<uint8_t> b = test::TinyFile();
  // Sizes by hand (content lengths; every record adds 9 bytes of opcode + uint64 length):
  //   Header   = 4+0 (profile "") + 4+1 (library "t")                         = 9
  //   Schema   = 2 + 4+1 ("S") + 4+6 ("omgidl") + 4+1 ("x")                    = 22
  //   Channel  = 2 + 2 + 4+2 ("/a") + 4+3 ("cdr") + 4 (empty map)              = 21
  //   Message  = 2 + 4 + 8 + 8 + 1                                             = 23
  //   chunk records = 31 + 30 + 32                                             = 93
  //   Chunk    = 8+8+8+4 + 4 (compression "") + 8 + 93                         = 133
  //   MessageIndex = 2 + 4 + 16                                                = 22
  //   DataEnd  = 4;  Statistics = 8+2+4+4+4+4+8+8 + 4+10 = 56
  //   ChunkIndex = 8+8+8+8 + 4+10 + 8 + 4 + 8+8 = 74;  SummaryOffset = 17;  Footer = 20
  ASSERT_EQ(b.size(), 562u);
  EXPECT_EQ(0, std::memcmp(b.data(), kMagic, 8));
  EXPECT_EQ(b[8], 0x01);  // Header
  EXPECT_EQ(Le(b, 9, 8), 9u);
  EXPECT_EQ(Le(b, 17, 4), 0u);  // profile ""
  EXPECT_EQ(Le(b, 21, 4), 1u);
  EXPECT_EQ(b[25], 't');

  EXPECT_EQ(b[26], 0x06);  // Chunk
  EXPECT_EQ(Le(b, 27, 8), 133u);
  EXPECT_EQ(Le(b, 35, 8), 1u);   // message_start_time
  EXPECT_EQ(Le(b, 43, 8), 1u);   // message_end_time
  EXPECT_EQ(Le(b, 51, 8), 93u);  // uncompressed_size
  const uint32_t chunk_crc = static_cast<uint32_t>(Le(b, 59, 4));
  EXPECT_EQ(Le(b, 63, 4), 0u);   // compression ""
  EXPECT_EQ(Le(b, 67, 8), 93u);  // records length
  const size_t records = 75;
  EXPECT_EQ(chunk_crc, ComputeCrc32(b.data() + records, 93));
  EXPECT_EQ(b[records], 0x03);  // Schema inside the chunk
  EXPECT_EQ(Le(b, records + 1, 8), 22u);
  EXPECT_EQ(Le(b, records + 9, 2), 1u);  // schema id 1
  EXPECT_EQ(b[records + 31], 0x04);      // Channel
  EXPECT_EQ(Le(b, records + 32, 8), 21u);
  EXPECT_EQ(Le(b, records + 40, 2), 0u);  // channel id 0
  EXPECT_EQ(Le(b, records + 42, 2), 1u);  // -> schema 1
  const size_t msg = records + 61;
  EXPECT_EQ(b[msg], 0x05);  // Message
  EXPECT_EQ(Le(b, msg + 1, 8), 23u);
  EXPECT_EQ(Le(b, msg + 9, 2), 0u);   // channel
  EXPECT_EQ(Le(b, msg + 11, 4), 7u);  // sequence
  EXPECT_EQ(Le(b, msg + 15, 8), 1u);  // log_time
  EXPECT_EQ(Le(b, msg + 23, 8), 2u);  // publish_time
  EXPECT_EQ(b[msg + 31], 0xAB);       // data

  EXPECT_EQ(b[168], 0x07);  // MessageIndex right after the chunk
  EXPECT_EQ(Le(b, 169, 8), 22u);
  EXPECT_EQ(Le(b, 177, 2), 0u);   // channel 0
  EXPECT_EQ(Le(b, 179, 4), 16u);  // one (log_time, offset) entry
  EXPECT_EQ(Le(b, 183, 8), 1u);
  EXPECT_EQ(Le(b, 191, 8), 61u);  // offset of the Message in the chunk's records

  EXPECT_EQ(b[199], 0x0F);  // DataEnd; its CRC covers bytes [0, 199)
  EXPECT_EQ(Le(b, 200, 8), 4u);
  EXPECT_EQ(Le(b, 208, 4), ComputeCrc32(b.data(), 199));

  // Summary: Schema, Channel, Statistics, ChunkIndex, each group once.
  EXPECT_EQ(b[212], 0x03);
  EXPECT_EQ(b[243], 0x04);
  EXPECT_EQ(b[273], 0x0B);
  EXPECT_EQ(Le(b, 274, 8), 56u);
  EXPECT_EQ(Le(b, 282, 8), 1u);  // message_count
  EXPECT_EQ(Le(b, 290, 2), 1u);  // schema_count
  EXPECT_EQ(Le(b, 292, 4), 1u);  // channel_count
  EXPECT_EQ(Le(b, 304, 4), 1u);  // chunk_count
  EXPECT_EQ(b[338], 0x08);       // ChunkIndex
  EXPECT_EQ(Le(b, 339, 8), 74u);
  EXPECT_EQ(Le(b, 363, 8), 26u);   // chunk_start_offset
  EXPECT_EQ(Le(b, 371, 8), 142u);  // chunk_length incl. opcode and length
  EXPECT_EQ(Le(b, 379, 4), 10u);   // one map entry
  EXPECT_EQ(Le(b, 383, 2), 0u);
  EXPECT_EQ(Le(b, 385, 8), 168u);  // MessageIndex offset
  EXPECT_EQ(Le(b, 393, 8), 31u);   // message_index_length

  // Summary offsets: one per group, (opcode, start, length).
  const size_t so = 421;
  const uint8_t ops[4] = {0x03, 0x04, 0x0B, 0x08};
  const uint64_t starts[4] = {212, 243, 273, 338};
  const uint64_t lengths[4] = {31, 30, 65, 83};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(b[so + 26 * i], 0x0E);
    EXPECT_EQ(b[so + 26 * i + 9], ops[i]);
    EXPECT_EQ(Le(b, so + 26 * i + 10, 8), starts[i]);
    EXPECT_EQ(Le(b, so + 26 * i + 18, 8), lengths[i]);
  }

  EXPECT_EQ(b[525], 0x02);  // Footer
  EXPECT_EQ(Le(b, 526, 8), 20u);
  EXPECT_EQ(Le(b, 534, 8), 212u);  // summary_start
  EXPECT_EQ(Le(b, 542, 8), 421u);  // summary_offset_start
  // Summary CRC: from the summary start through the footer's summary_offset_start field.
  EXPECT_EQ(Le(b, 550, 4), ComputeCrc32(b.data() + 212, 550 - 212));
  EXPECT_EQ(0, std::memcmp(b.data() + 554, kMagic, 8));

  auto r = McapReader::FromBytes(b);
  ASSERT_TRUE(r) << r.reason;
  EXPECT_TRUE(r->has_summary());
  ASSERT_EQ(r->messages().size(), 1u);
  EXPECT_EQ(r->messages()[0].file_offset, msg);
}

TEST(McapLayout, EmptyFileHasHeaderDataEndStatisticsFooter) {
  std::vector<uint8_t> b;
  auto w = test::MemoryWriter(&b);
  ASSERT_TRUE(w->Close());
  EXPECT_EQ(b[8], 0x01);
  auto r = McapReader::FromBytes(b);
  ASSERT_TRUE(r) << r.reason;
  EXPECT_TRUE(r->messages().empty());
  EXPECT_TRUE(r->Topics().empty());
  EXPECT_EQ(r->library(), "roamer_mcap 0.1");
  EXPECT_FALSE(w->Close());  // a second close is an error, not a second footer
}
