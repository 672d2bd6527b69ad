// The UDP datagram codec: layout, CRC, and every malformed case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "roamer/lidar/datagram.h"

namespace roamer::lidar {
namespace {

LidarPoseSample Example(bool with_cov) {
  LidarPoseSample s;
  s.stamp_ns = 1'700'000'000'123'456'789;
  s.seq = 42;
  s.has_seq = true;
  s.p_odom_lidar_m = Vec3(1.5, -2.25, 0.125);
  s.q_odom_lidar = Quat(Eigen::AngleAxisd(0.3, Vec3(0.1, 0.2, 0.9).normalized()));
  s.quality = 0.75f;
  if (with_cov) {
    s.has_covariance = true;
    s.covariance_lidar = Mat6::Identity() * 1e-4;
    s.covariance_lidar(1, 4) = s.covariance_lidar(4, 1) = 2e-5;
  }
  return s;
}

void Recrc(std::vector<uint8_t>* d) {
  const uint32_t c = Crc32(d->data(), d->size() - 4);
  for (int i = 0; i < 4; ++i) (*d)[d->size() - 4 + i] = static_cast<uint8_t>(c >> (8 * i));
}

template <typename T>
void Poke(std::vector<uint8_t>* d, size_t off, T v) {
  std::memcpy(d->data() + off, &v, sizeof v);  // the test host is little-endian (x86_64/arm64)
  Recrc(d);
}

TEST(LidarDatagram, Crc32KnownVector) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
}

TEST(LidarDatagram, LayoutIsLittleEndianAsDocumented) {
  const std::vector<uint8_t> d = EncodeLidarDatagram(Example(false));
  ASSERT_EQ(d.size(), kDatagramSizeNoCov);
  EXPECT_EQ(std::string(d.begin(), d.begin() + 4), "RLDO");
  EXPECT_EQ(d[4], 1);  // version
  EXPECT_EQ(d[5], 0);
  EXPECT_EQ(d[6], 0);   // flags
  EXPECT_EQ(d[8], 42);  // sequence
  int64_t stamp;
  std::memcpy(&stamp, d.data() + 12, 8);
  EXPECT_EQ(stamp, 1'700'000'000'123'456'789);
  double x;
  std::memcpy(&x, d.data() + 20, 8);
  EXPECT_EQ(x, 1.5);
  double qw;
  std::memcpy(&qw, d.data() + 68, 8);
  EXPECT_DOUBLE_EQ(qw, Example(false).q_odom_lidar.w());
  float quality;
  std::memcpy(&quality, d.data() + 76, 4);
  EXPECT_EQ(quality, 0.75f);
  EXPECT_EQ(EncodeLidarDatagram(Example(true)).size(), kDatagramSizeWithCov);
}

TEST(LidarDatagram, RoundTripWithAndWithoutCovariance) {
  for (bool cov : {false, true}) {
    LidarPoseSample in = Example(cov);
    in.reset_flag = cov;
    const std::vector<uint8_t> d = EncodeLidarDatagram(in);
    LidarPoseSample out;
    ASSERT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kNone);
    EXPECT_EQ(out.stamp_ns, in.stamp_ns);
    EXPECT_EQ(out.seq, 42u);
    EXPECT_TRUE(out.has_seq);
    EXPECT_EQ(out.p_odom_lidar_m, in.p_odom_lidar_m);
    EXPECT_EQ(out.q_odom_lidar.coeffs(), in.q_odom_lidar.coeffs());
    EXPECT_EQ(out.quality, 0.75f);
    EXPECT_EQ(out.reset_flag, cov);
    EXPECT_EQ(out.has_covariance, cov);
    if (cov) {
      EXPECT_EQ(out.covariance_lidar, in.covariance_lidar);
    }
  }
}

TEST(LidarDatagram, WrongSizesAreRejectedWithoutReadingBeyond) {
  const std::vector<uint8_t> d = EncodeLidarDatagram(Example(true));
  LidarPoseSample out;
  for (size_t n : {size_t{0}, size_t{3}, size_t{83}, size_t{85}, size_t{371}})
    EXPECT_EQ(DecodeLidarDatagram(d.data(), n, &out), DatagramError::kWrongSize) << n;
  std::vector<uint8_t> longer = d;
  longer.push_back(0);
  EXPECT_EQ(DecodeLidarDatagram(longer.data(), longer.size(), &out), DatagramError::kWrongSize);
  EXPECT_EQ(DecodeLidarDatagram(nullptr, 84, &out), DatagramError::kWrongSize);
  // Flags say "covariance" but the datagram is the short one.
  std::vector<uint8_t> s = EncodeLidarDatagram(Example(false));
  Poke<uint16_t>(&s, 6, kDatagramFlagCovariance);
  EXPECT_EQ(DecodeLidarDatagram(s.data(), s.size(), &out), DatagramError::kWrongSize);
}

TEST(LidarDatagram, HeaderFieldsAreChecked) {
  LidarPoseSample out;
  std::vector<uint8_t> d = EncodeLidarDatagram(Example(false));
  Poke<uint32_t>(&d, 0, 0x12345678u);
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kBadMagic);
  d = EncodeLidarDatagram(Example(false));
  Poke<uint16_t>(&d, 4, 2);
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kBadVersion);
  d = EncodeLidarDatagram(Example(false));
  Poke<uint16_t>(&d, 6, 0x0004);
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kUnknownFlags);
}

TEST(LidarDatagram, EveryFlippedBitFailsTheCrc) {
  const std::vector<uint8_t> good = EncodeLidarDatagram(Example(true));
  LidarPoseSample out;
  // Flip one bit in each byte of the payload after the header (a header flip may fail earlier).
  for (size_t i = 8; i < good.size(); ++i) {
    std::vector<uint8_t> d = good;
    d[i] ^= static_cast<uint8_t>(1u << (i % 8));
    EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kBadCrc) << i;
  }
}

TEST(LidarDatagram, ValuesAreChecked) {
  LidarPoseSample out;
  std::vector<uint8_t> d = EncodeLidarDatagram(Example(false));
  Poke<double>(&d, 28, std::nan(""));  // position y
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kNonFinite);
  d = EncodeLidarDatagram(Example(false));
  Poke<double>(&d, 44, INFINITY);  // qx
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kNonFinite);
  d = EncodeLidarDatagram(Example(false));
  Poke<float>(&d, 76, 1.5f);
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kBadQuality);
  d = EncodeLidarDatagram(Example(false));
  Poke<int64_t>(&d, 12, -5);  // stamp
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kOutOfRange);
  d = EncodeLidarDatagram(Example(false));
  Poke<double>(&d, 20, 1e12);  // position x
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kOutOfRange);
  d = EncodeLidarDatagram(Example(true));
  Poke<double>(&d, 80 + 8 * (6 * 1 + 4), 9e-5);  // cov(1,4) ≠ cov(4,1)
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kBadCovariance);
  d = EncodeLidarDatagram(Example(true));
  Poke<double>(&d, 80 + 8 * 14, -1e-4);  // cov(2,2) < 0
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kBadCovariance);
  d = EncodeLidarDatagram(Example(true));
  Poke<double>(&d, 80 + 8 * 35, std::nan(""));
  EXPECT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kNonFinite);
  // A non-unit quaternion is decoded as is: the chain rejects it (and counts it there).
  LidarPoseSample big = Example(false);
  big.q_odom_lidar.coeffs() *= 2.0;
  d = EncodeLidarDatagram(big);
  ASSERT_EQ(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kNone);
  EXPECT_NEAR(out.q_odom_lidar.norm(), 2.0, 1e-12);
}

TEST(LidarDatagram, RandomGarbageNeverDecodes) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  LidarPoseSample out;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> d(trial % 2 ? kDatagramSizeNoCov : kDatagramSizeWithCov);
    for (auto& b : d) b = static_cast<uint8_t>(byte(rng));
    EXPECT_NE(DecodeLidarDatagram(d.data(), d.size(), &out), DatagramError::kNone);
  }
}

}  // namespace
}  // namespace roamer::lidar
