// Beam file format: round trip, random access, and clear errors for wrong magic, truncation,
// trailing bytes, corruption (checksum), bad dimensions and NaN power.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "roamer/formats/beam_file.h"
#include "roamer/radar/synthetic_beam.h"

namespace roamer::formats {
namespace {

RadarWaveform Wf() {
  RadarWaveform wf;
  wf.n_range = 24;
  wf.n_doppler = 40;
  wf.range_res_m = 0.7;
  wf.doppler_res_mps = 0.2;
  return wf;
}

std::string TmpPath(const std::string& name) {
  return std::string(ROAMER_BINARY_DIR) + "/test_beam_file_" + name + ".rbeam";
}

std::vector<RadarBeam> Beams(int n) {
  std::vector<RadarBeam> v(n);
  radar::SyntheticBeamSpec spec;
  for (int i = 0; i < n; ++i)
    radar::SynthesizeBeam(Wf(), spec, 0.01 * i, -0.04, 1000 + 10 * i, i, 9 + i, &v[i]);
  return v;
}

std::string WriteFile(const std::string& name, int n) {
  const std::string path = TmpPath(name);
  BeamFileWriter w;
  EXPECT_TRUE(w.Open(path, Wf()));
  for (const auto& b : Beams(n)) EXPECT_TRUE(w.Write(b));
  EXPECT_TRUE(w.Close());
  return path;
}

std::vector<char> Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void Dump(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), bytes.size());
}

TEST(Crc32, KnownCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(s, 9), 0xCBF43926u);
  // Chaining equals one pass, also across the 8-byte blocks.
  std::vector<uint8_t> data(1000);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 31 + 7);
  EXPECT_EQ(Crc32(data.data() + 13, 987, Crc32(data.data(), 13)), Crc32(data.data(), 1000));
}

TEST(BeamFile, RoundTripIsBitExactWithRandomAccess) {
  const auto beams = Beams(5);
  const std::string path = WriteFile("roundtrip", 5);
  BeamFileReader r;
  ASSERT_TRUE(r.Open(path)) << r.Open(path).reason;
  EXPECT_EQ(r.info().beam_count, 5u);
  EXPECT_EQ(r.info().n_range, 24);
  EXPECT_EQ(r.info().n_doppler, 40);
  EXPECT_EQ(r.info().n_pixels, 12);
  EXPECT_DOUBLE_EQ(r.Waveform().doppler_res_mps, 0.2);
  EXPECT_DOUBLE_EQ(r.Waveform().range_res_m, 0.7);
  for (uint64_t i : {3u, 0u, 4u, 1u, 2u}) {
    RadarBeam b;
    ASSERT_TRUE(r.Read(i, &b));
    EXPECT_EQ(b.seq, beams[i].seq);
    EXPECT_EQ(b.stamp_ns, beams[i].stamp_ns);
    EXPECT_EQ(b.azimuth_rad, beams[i].azimuth_rad);
    EXPECT_EQ(b.elevation_rad, beams[i].elevation_rad);
    EXPECT_EQ(b.power, beams[i].power);
  }
  RadarBeam b;
  const Status s = r.Read(5, &b);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("out of range"), std::string::npos);
}

TEST(BeamFile, WrongMagicIsNamed) {
  const std::string path = WriteFile("magic", 2);
  auto bytes = Slurp(path);
  bytes[0] = 'X';
  Dump(path, bytes);
  BeamFileReader r;
  const Status s = r.Open(path);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("bad magic"), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find(path), std::string::npos) << s.reason;
}

TEST(BeamFile, TruncatedAndTrailingBytesAreRejected) {
  const std::string path = WriteFile("trunc", 3);
  auto bytes = Slurp(path);
  auto cut = bytes;
  cut.resize(bytes.size() - 100);
  Dump(path, cut);
  BeamFileReader r;
  Status s = r.Open(path);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("truncated"), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("2 whole records"), std::string::npos) << s.reason;
  auto extra = bytes;
  extra.push_back(0);
  Dump(path, extra);
  s = r.Open(path);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("trailing"), std::string::npos) << s.reason;
  Dump(path, std::vector<char>(bytes.begin(), bytes.begin() + 30));
  s = r.Open(path);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("header"), std::string::npos) << s.reason;
}

TEST(BeamFile, CorruptPowerFailsTheChecksum) {
  const std::string path = WriteFile("crc", 3);
  auto bytes = Slurp(path);
  const size_t rec = BeamRecordBytes(24, 40, 12);
  bytes[kBeamFileHeaderBytes + rec + 56 + 1000] ^= 0x10;  // one bit of beam 1
  Dump(path, bytes);
  BeamFileReader r;
  ASSERT_TRUE(r.Open(path));
  RadarBeam b;
  EXPECT_TRUE(r.Read(0, &b));
  const Status s = r.Read(1, &b);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("checksum"), std::string::npos) << s.reason;
  EXPECT_TRUE(r.Read(2, &b));
}

TEST(BeamFile, HeaderCorruptionIsRejected) {
  const std::string path = WriteFile("hdr", 1);
  auto bytes = Slurp(path);
  bytes[16] ^= 1;  // n_range
  Dump(path, bytes);
  BeamFileReader r;
  Status s = r.Open(path);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("checksum"), std::string::npos) << s.reason;
}

TEST(BeamRecord, ImpossibleStampAndAnglesAreRejected) {
  const RadarBeam b = Beams(1)[0];
  auto decode = [](const RadarBeam& c) {
    std::vector<uint8_t> rec;
    EXPECT_TRUE(EncodeBeamRecord(c, &rec));
    RadarBeam out;
    return DecodeBeamRecord(rec.data(), rec.size(), &out);
  };
  RadarBeam c = b;
  c.stamp_ns = -1;
  EXPECT_NE(decode(c).reason.find("stamp_ns not positive"), std::string::npos);
  c = b;
  c.azimuth_rad = 4.0;
  EXPECT_NE(decode(c).reason.find("outside"), std::string::npos);
  c = b;
  c.elevation_rad = -1.6;
  EXPECT_NE(decode(c).reason.find("outside"), std::string::npos);
  EXPECT_TRUE(decode(b)) << decode(b).reason;  // the good beam still decodes
}

// A header with a valid CRC but an impossible value: infinite resolution, or a beam count whose
// product with the record size would wrap the expected file size.
TEST(BeamFile, ImpossibleHeaderValuesAreRejected) {
  for (int which = 0; which < 2; ++which) {
    const std::string path = WriteFile("impossible" + std::to_string(which), 1);
    auto bytes = Slurp(path);
    if (which == 0) {
      const double inf = INFINITY;
      std::memcpy(&bytes[40], &inf, 8);  // range_res_m
    } else {
      const uint64_t count = ~0ull / 3;
      std::memcpy(&bytes[32], &count, 8);  // beam_count
    }
    const uint32_t crc = Crc32(bytes.data(), 60);
    std::memcpy(&bytes[60], &crc, 4);
    Dump(path, bytes);
    BeamFileReader r;
    const Status s = r.Open(path);
    EXPECT_FALSE(s);
    EXPECT_NE(s.reason.find(which == 0 ? "finite" : "impossible"), std::string::npos) << s.reason;
  }
}

TEST(BeamRecord, NanAndNegativePowerAreRejectedNamingTheCell) {
  RadarBeam b = Beams(1)[0];
  for (float bad : {std::nanf(""), -2.0f, INFINITY}) {
    RadarBeam c = b;
    c.power[2 * 24 * 40 + 5 * 40 + 6] = bad;  // pixel 2, cell (5, 6)
    std::vector<uint8_t> rec;
    ASSERT_TRUE(EncodeBeamRecord(c, &rec));
    RadarBeam out;
    const Status s = DecodeBeamRecord(rec.data(), rec.size(), &out);
    EXPECT_FALSE(s);
    EXPECT_NE(s.reason.find("pixel 2 cell (5, 6)"), std::string::npos) << s.reason;
  }
}

TEST(BeamRecord, SizeMismatchAndBadPrefix) {
  const RadarBeam b = Beams(1)[0];
  std::vector<uint8_t> rec;
  ASSERT_TRUE(EncodeBeamRecord(b, &rec));
  RadarBeam out;
  ASSERT_TRUE(DecodeBeamRecord(rec.data(), rec.size(), &out));
  EXPECT_EQ(out.power, b.power);
  EXPECT_FALSE(DecodeBeamRecord(rec.data(), rec.size() - 4, &out));
  EXPECT_FALSE(DecodeBeamRecord(rec.data(), 10, &out));
  size_t n = 0;
  EXPECT_TRUE(PeekBeamRecordBytes(rec.data(), &n));
  EXPECT_EQ(n, rec.size());
  auto bad = rec;
  bad[4] = 0xFF; bad[5] = 0xFF; bad[6] = 0xFF; bad[7] = 0xFF;  // absurd length
  EXPECT_FALSE(PeekBeamRecordBytes(bad.data(), &n));
  bad = rec;
  bad[1] = 'X';
  EXPECT_FALSE(PeekBeamRecordBytes(bad.data(), &n));
  // Dimensions inconsistent with the length (CRC recomputed so only the size check can fire).
  bad = rec;
  bad[40] = 25;  // n_range 24 → 25
  const uint32_t crc = Crc32(bad.data(), bad.size() - 4);
  std::memcpy(bad.data() + bad.size() - 4, &crc, 4);
  const Status s = DecodeBeamRecord(bad.data(), bad.size(), &out);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("do not match"), std::string::npos) << s.reason;
  // Wrong number of power values is refused at encode time.
  RadarBeam short_beam = b;
  short_beam.power.pop_back();
  std::vector<uint8_t> r2;
  EXPECT_FALSE(EncodeBeamRecord(short_beam, &r2));
}

TEST(BeamFile, WriterRefusesBeamsOfOtherDimensions) {
  BeamFileWriter w;
  ASSERT_TRUE(w.Open(TmpPath("dims"), Wf()));
  RadarBeam b = Beams(1)[0];
  b.n_doppler = 20;
  EXPECT_FALSE(w.Write(b));
  EXPECT_TRUE(w.Close());
  BeamFileReader r;
  ASSERT_TRUE(r.Open(TmpPath("dims")));
  EXPECT_EQ(r.info().beam_count, 0u);
}

}  // namespace
}  // namespace roamer::formats
