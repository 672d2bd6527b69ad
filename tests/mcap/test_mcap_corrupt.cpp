// Truncated and corrupt files: a clear error every time, never a crash or an out-of-bounds read
// (run under ASan/valgrind to see the latter), and recovery of complete records when asked.
#include <gtest/gtest.h>

#include <random>

#include "roamer/mcap/format.h"
#include "roamer/mcap/reader.h"
#include "test_util.h"

using namespace roamer::mcap;

namespace {

std::vector<uint8_t> SmallFile() {
  std::vector<uint8_t> bytes;
  WriterOptions o;
  o.chunk_size_bytes = 200;  // three messages per chunk or so
  auto w = test::MemoryWriter(&bytes, o);
  const uint16_t s = *w->AddSchema("roamer::msg::Imu", "omgidl", "module m { struct Imu {}; };");
  const uint16_t a = *w->AddChannel(s, "roamer/imu", "cdr");
  const uint16_t b = *w->AddChannel(s, "roamer/imu2", "cdr");
  for (uint32_t i = 0; i < 12; ++i) {
    std::vector<uint8_t> p(20 + i, static_cast<uint8_t>(i));
    (void)w->WriteMessage({i % 3 ? a : b, i, 1000 + i, 900 + i, p.data(), p.size()});
  }
  (void)w->Close();
  return bytes;
}

bool Contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

}  // namespace

TEST(McapCorrupt, EveryTruncationIsAnError) {
  const std::vector<uint8_t> full = SmallFile();
  ASSERT_TRUE(McapReader::FromBytes(full));
  for (size_t n = 0; n < full.size(); ++n) {
    std::vector<uint8_t> cut(full.begin(), full.begin() + n);
    auto r = McapReader::FromBytes(cut);
    ASSERT_FALSE(r) << "prefix of " << n << " bytes was accepted";
    ASSERT_FALSE(r.reason.empty());
    if (n >= 8) {
      EXPECT_TRUE(Contains(r.reason, "truncated")) << n << ": " << r.reason;
    }
  }
  EXPECT_TRUE(Contains(McapReader::FromBytes({}).reason, "empty"));
}

TEST(McapCorrupt, RecoveryKeepsTheCompleteChunksOfATruncatedFile) {
  const std::vector<uint8_t> full = SmallFile();
  auto whole = McapReader::FromBytes(full);
  ASSERT_TRUE(whole);
  ReaderOptions recover;
  recover.recover_truncated = true;
  size_t last_count = 0;
  size_t recovered_files = 0;
  for (size_t n = 0; n < full.size(); ++n) {
    std::vector<uint8_t> cut(full.begin(), full.begin() + n);
    auto r = McapReader::FromBytes(cut, recover);
    if (!r) continue;  // cut before the header ends: nothing to recover
    ++recovered_files;
    ASSERT_TRUE(r->truncated()) << n;
    EXPECT_FALSE(r->truncation_note().empty());
    // Messages only ever grow with the prefix, and each is a real one of the full file.
    ASSERT_GE(r->messages().size(), last_count) << n;
    last_count = r->messages().size();
    for (const auto& m : r->messages()) ASSERT_LE(m.file_offset + m.size, n);
  }
  EXPECT_EQ(last_count, whole->messages().size());
  EXPECT_GT(recovered_files, full.size() / 2);
}

TEST(McapCorrupt, EveryFlippedByteIsDetected) {
  const std::vector<uint8_t> full = SmallFile();
  for (size_t i = 0; i < full.size(); ++i) {
    std::vector<uint8_t> bad = full;
    bad[i] ^= 0xFF;
    auto r = McapReader::FromBytes(bad);
    ASSERT_FALSE(r) << "flipping byte " << i << " went unnoticed";
    ASSERT_FALSE(r.reason.empty());
  }
}

TEST(McapCorrupt, SpecificErrorsNameTheProblem) {
  const std::vector<uint8_t> full = SmallFile();
  auto whole = McapReader::FromBytes(full);
  ASSERT_TRUE(whole);
  // First payload byte of the first message: after opcode, length, channel, seq, two stamps.
  const size_t payload = whole->messages()[0].file_offset + 9 + 2 + 4 + 8 + 8;
  {
    std::vector<uint8_t> bad = full;
    bad[1] = 'X';
    EXPECT_TRUE(Contains(McapReader::FromBytes(bad).reason, "bad magic"));
  }
  {
    std::vector<uint8_t> bad = full;
    ASSERT_GT(bad.size(), 16u);
    bad.at(bad.size() - 1) ^= 1;
    EXPECT_TRUE(Contains(McapReader::FromBytes(bad).reason, "closing magic"));
  }
  {
    // A payload byte in the first chunk: the chunk CRC catches it.
    std::vector<uint8_t> bad = full;
    bad[payload] ^= 0x01;
    auto r = McapReader::FromBytes(bad);
    EXPECT_TRUE(Contains(r.reason, "CRC mismatch")) << r.reason;
  }
  {
    // The first chunk's length field made huge: record length past the end of the file.
    std::vector<uint8_t> bad = full;
    const size_t chunk = 8 + 9 + static_cast<size_t>(test::Le(full, 9, 8));
    ASSERT_EQ(bad[chunk], 0x06);
    bad[chunk + 1 + 6] = 0x7F;
    auto r = McapReader::FromBytes(bad);
    EXPECT_TRUE(
        Contains(r.reason, "Chunk record at offset " + std::to_string(chunk) + " has length"))
        << r.reason;
  }
  {
    // With CRC checks off, a payload flip is not detectable; the structure still is.
    std::vector<uint8_t> bad = full;
    bad[payload] ^= 0x01;
    ReaderOptions no_crc;
    no_crc.check_crcs = false;
    auto r = McapReader::FromBytes(bad, no_crc);
    EXPECT_TRUE(r) << r.reason;
  }
  {
    std::vector<uint8_t> bad = full;
    bad.push_back(0);
    EXPECT_TRUE(Contains(McapReader::FromBytes(bad).reason, "stray bytes"));
  }
}

TEST(McapCorrupt, CorruptZstdChunkIsAnErrorNotMisread) {
  // Hand-made file: magic, Header, a Chunk claiming zstd over 3 bytes that are no zstd frame,
  // DataEnd, Footer, magic (CRCs 0).
  std::vector<uint8_t> b(kMagic, kMagic + 8);
  auto u = [&](uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  b.push_back(0x01);
  u(8, 8);
  u(0, 4);
  u(0, 4);
  b.push_back(0x06);
  u(8 + 8 + 8 + 4 + 4 + 4 + 8 + 3, 8);
  u(0, 8);
  u(0, 8);
  u(3, 8);
  u(0, 4);
  u(4, 4);
  for (char c : std::string("zstd")) b.push_back(static_cast<uint8_t>(c));
  u(3, 8);
  u(0xABCDEF, 3);
  b.push_back(0x0F);
  u(4, 8);
  u(0, 4);
  b.push_back(0x02);
  u(20, 8);
  u(0, 8);
  u(0, 8);
  u(0, 4);
  b.insert(b.end(), kMagic, kMagic + 8);
  auto r = McapReader::FromBytes(b);
  ASSERT_FALSE(r);
  EXPECT_TRUE(Contains(r.reason, "zstd")) << r.reason;
}

TEST(McapCorrupt, RandomDamageNeverCrashes) {
  const std::vector<uint8_t> full = SmallFile();
  std::mt19937 rng(7);
  ReaderOptions recover;
  recover.recover_truncated = true;
  int accepted = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    std::vector<uint8_t> bad = full;
    const int hits = 1 + static_cast<int>(rng() % 8);
    for (int h = 0; h < hits; ++h) bad[rng() % bad.size()] = static_cast<uint8_t>(rng());
    if (rng() % 2) bad.resize(rng() % bad.size());
    auto r = McapReader::FromBytes(bad, recover);
    if (r) {
      ++accepted;
      for (const auto& m : r->messages()) ASSERT_LE(m.file_offset + m.size, bad.size());
    }
  }
  // Only truncations that leave complete records are recovered; damage inside them is caught.
  RecordProperty("accepted", accepted);
}
