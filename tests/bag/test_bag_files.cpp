// Both bag formats written by BagWriter with every chunk compression they allow, read back by
// BagFile; damaged files give errors that say what and where.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "roamer/bag/bag_file.h"
#include "roamer/bag/ros_types.h"

namespace roamer::bag {
namespace {

std::string TmpPath(const std::string& name) { return std::string(ROAMER_BINARY_DIR) + "/test_bag_" + name; }

std::vector<uint8_t> ReadAll(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void WriteAll(const std::string& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// 2000 IMU messages and 50 clouds: several chunks at the writers' default chunk sizes.
void WriteSample(const std::string& path, BagFormat f, const std::string& compression) {
  BagWriter::Options o;
  o.format = f;
  o.compression = compression;
  auto w = BagWriter::Open(path, o);
  ASSERT_TRUE(w) << w.reason;
  auto imu = (*w)->AddTopic("/imu", "sensor_msgs/Imu");
  auto pc = (*w)->AddTopic("/radar", "sensor_msgs/PointCloud2");
  ASSERT_TRUE(imu && pc);
  const Dialect d = (*w)->dialect();
  PointFieldNames names;
  names.snr = "intensity";
  for (int i = 0; i < 2000; ++i) {
    ImuReading r;
    r.stamp_ns = 1'700'000'000'000'000'000LL + i * 2'500'000LL;
    r.frame_id = "imu";
    r.angular_velocity = Vec3(i * 1e-3, -0.5, 0.25);
    r.linear_acceleration = Vec3(0.1, 0.2, 9.8 + i * 1e-4);
    ASSERT_TRUE((*w)->Write(*imu, r.stamp_ns + 1000, MakeImu(d, r, i)));
    if (i % 40 == 0) {
      std::vector<CloudPoint> pts;
      for (int k = 0; k < 64; ++k) pts.push_back({k * 0.5, 1.0, -0.25, -3.0 + k * 0.01, 15.0});
      ASSERT_TRUE((*w)->Write(*pc, r.stamp_ns + 2000, MakePointCloud(d, r.stamp_ns, "radar", i / 40, pts, names)));
    }
  }
  ASSERT_TRUE((*w)->Close());
}

struct Case {
  BagFormat format;
  const char* compression;
};

class BagRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(BagRoundTrip, EveryMessageDecodesToWhatWasWritten) {
  const Case c = GetParam();
  const std::string path = TmpPath(std::string(ToString(c.format)) + "_" + c.compression);
  WriteSample(path, c.format, c.compression);
  auto f = BagFile::Open(path);
  ASSERT_TRUE(f) << f.reason;
  EXPECT_EQ(f->format(), c.format);
  ASSERT_EQ(f->topics().size(), 2u);
  const int imu = f->FindTopic("/imu"), pc = f->FindTopic("/radar");
  ASSERT_GE(imu, 0);
  ASSERT_GE(pc, 0);
  EXPECT_EQ(f->topics()[imu].type, "sensor_msgs/Imu");
  EXPECT_EQ(f->topics()[imu].message_count, 2000u);
  EXPECT_EQ(f->topics()[pc].message_count, 50u);
  PointFieldNames names;
  names.snr = "intensity";
  for (const BagMessage& m : f->messages()) {
    auto v = f->Decode(m);
    ASSERT_TRUE(v) << v.reason;
    if (static_cast<int>(m.topic) == imu) {
      auto r = ReadImu(*v);
      ASSERT_TRUE(r) << r.reason;
      EXPECT_EQ(r->stamp_ns, 1'700'000'000'000'000'000LL + static_cast<int64_t>(m.index) * 2'500'000LL);
      EXPECT_EQ(r->angular_velocity.x(), m.index * 1e-3);
      EXPECT_EQ(m.log_time_ns, static_cast<uint64_t>(r->stamp_ns + 1000));
    } else {
      auto r = ReadPointCloud(*v, names);
      ASSERT_TRUE(r) << r.reason;
      ASSERT_EQ(r->points.size(), 64u);
      EXPECT_EQ(r->points[10].x, 5.0);
      EXPECT_FLOAT_EQ(static_cast<float>(r->points[10].doppler), -2.9f);
    }
  }
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, BagRoundTrip,
                         ::testing::Values(Case{BagFormat::kRos1Bag, "none"}, Case{BagFormat::kRos1Bag, "bz2"},
                                           Case{BagFormat::kRos1Bag, "lz4"}, Case{BagFormat::kMcapRos2, "none"},
                                           Case{BagFormat::kMcapRos2, "zstd"}, Case{BagFormat::kMcapRos2, "lz4"}));

TEST(BagDamage, TruncatedFilesAreErrorsInBothFormats) {
  for (Case c : {Case{BagFormat::kRos1Bag, "lz4"}, Case{BagFormat::kMcapRos2, "zstd"}}) {
    const std::string path = TmpPath("trunc");
    WriteSample(path, c.format, c.compression);
    std::vector<uint8_t> b = ReadAll(path);
    for (double frac : {0.3, 0.7, 0.999}) {
      std::vector<uint8_t> cut(b.begin(), b.begin() + static_cast<long>(b.size() * frac));
      WriteAll(path, cut);
      auto f = BagFile::Open(path);
      EXPECT_FALSE(f) << ToString(c.format) << " cut at " << frac;
      EXPECT_FALSE(f.reason.empty());
    }
    std::remove(path.c_str());
  }
}

// Replaces the first occurrence of a same-length string in the file.
void Patch(std::vector<uint8_t>* b, const std::string& from, const std::string& to) {
  auto it = std::search(b->begin(), b->end(), from.begin(), from.end());
  ASSERT_NE(it, b->end()) << from;
  std::copy(to.begin(), to.end(), it);
}

TEST(BagDamage, UnknownCompressionIsNamed) {
  const std::string path = TmpPath("comp");
  WriteSample(path, BagFormat::kRos1Bag, "none");
  std::vector<uint8_t> b = ReadAll(path);
  Patch(&b, "compression=none", "compression=xz00");
  WriteAll(path, b);
  auto f = BagFile::Open(path);
  ASSERT_FALSE(f);
  EXPECT_NE(f.reason.find("unknown compression 'xz00'"), std::string::npos) << f.reason;

  WriteSample(path, BagFormat::kMcapRos2, "zstd");
  b = ReadAll(path);
  Patch(&b, "zstd", "zzzz");
  WriteAll(path, b);
  f = BagFile::Open(path);
  ASSERT_FALSE(f);
  EXPECT_NE(f.reason.find("'zzzz'"), std::string::npos) << f.reason;
  std::remove(path.c_str());
}

TEST(BagDamage, BadMessageNamesTopicAndIndex) {
  // A PointCloud2 whose data length claims more than the message holds: the container is fine,
  // decoding that one message fails with its topic and index.
  const std::string path = TmpPath("badmsg");
  {
    BagWriter::Options o;
    o.format = BagFormat::kRos1Bag;
    auto w = BagWriter::Open(path, o);
    ASSERT_TRUE(w);
    auto imu = (*w)->AddTopic("/imu", "sensor_msgs/Imu");
    ASSERT_TRUE(imu);
    for (int i = 0; i < 3; ++i) {
      ImuReading r;
      r.frame_id = i == 2 ? "ABCDEFGH" : "imu";
      ASSERT_TRUE((*w)->Write(*imu, 1000 + i, MakeImu(Dialect::kRos1, r, i)));
    }
    ASSERT_TRUE((*w)->Close());
  }
  std::vector<uint8_t> b = ReadAll(path);
  // The third message's frame_id length field: claim 2^31 bytes.
  const std::string marker = std::string("\x08\0\0\0", 4) + "ABCDEFGH";
  auto it = std::search(b.begin(), b.end(), marker.begin(), marker.end());
  ASSERT_NE(it, b.end());
  it[3] = 0x7F;
  WriteAll(path, b);
  auto f = BagFile::Open(path);
  ASSERT_TRUE(f) << f.reason;
  ASSERT_EQ(f->messages().size(), 3u);
  EXPECT_TRUE(f->Decode(f->messages()[0]));
  auto v = f->Decode(f->messages()[2]);
  ASSERT_FALSE(v);
  EXPECT_NE(v.reason.find("topic /imu message 2"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("frame_id"), std::string::npos) << v.reason;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace roamer::bag
