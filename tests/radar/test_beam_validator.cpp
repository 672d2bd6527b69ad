// BeamValidator: malformed and out-of-order beams are rejected with a reason and counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "roamer/radar/beam_validator.h"

namespace roamer::radar {
namespace {

RadarWaveform Wf() {
  RadarWaveform wf;
  wf.n_range = 16;
  wf.n_doppler = 32;
  return wf;
}

RadarBeam GoodBeam(int64_t stamp, uint32_t seq) {
  const RadarWaveform wf = Wf();
  RadarBeam b;
  b.stamp_ns = stamp;
  b.seq = seq;
  b.n_range = wf.n_range;
  b.n_doppler = wf.n_doppler;
  b.n_pixels = wf.pixels();
  b.power.assign(wf.cells_per_beam(), 1.0f);
  return b;
}

TEST(BeamValidator, AcceptsGoodBeamsInOrder) {
  BeamValidator v(Wf());
  EXPECT_TRUE(v.Check(GoodBeam(100, 1)).ok());
  EXPECT_TRUE(v.Check(GoodBeam(200, 2)).ok());
  EXPECT_EQ(v.count(RadarRejectReason::kNone), 2u);
}

TEST(BeamValidator, RejectsWrongSizes) {
  BeamValidator v(Wf());
  RadarBeam b = GoodBeam(100, 1);
  b.power.pop_back();
  auto r = v.Check(b);
  EXPECT_EQ(r.reason, RadarRejectReason::kMalformed);
  EXPECT_NE(r.detail.find("power values"), std::string::npos) << r.detail;
  b = GoodBeam(100, 1);
  b.n_doppler = 64;
  b.power.resize(b.power.size() * 2, 1.0f);
  EXPECT_EQ(v.Check(b).reason, RadarRejectReason::kMalformed);
  b = GoodBeam(100, 1);
  b.n_pixels = 11;
  EXPECT_EQ(v.Check(b).reason, RadarRejectReason::kMalformed);
  EXPECT_EQ(v.count(RadarRejectReason::kMalformed), 3u);
  // Malformed beams do not advance the stamp: the same stamp is still fine afterwards.
  EXPECT_TRUE(v.Check(GoodBeam(100, 1)).ok());
}

TEST(BeamValidator, RejectsNanInfAndNegativePowerNamingTheCell) {
  BeamValidator v(Wf());
  const RadarWaveform wf = Wf();
  int64_t stamp = 10;
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), -1e-3f,
                    std::numeric_limits<float>::infinity(), -0.0f}) {
    RadarBeam b = GoodBeam(++stamp, 1);
    const size_t idx = 5 * wf.cells_per_pixel() + 3 * wf.n_doppler + 7;  // pixel 5, (3, 7)
    b.power[idx] = bad;
    const auto r = v.Check(b);
    if (bad == 0.0f) {  // −0 is a valid zero power
      EXPECT_TRUE(r.ok());
      continue;
    }
    EXPECT_EQ(r.reason, RadarRejectReason::kMalformed) << bad;
    EXPECT_NE(r.detail.find("pixel 5 cell (3, 7)"), std::string::npos) << r.detail;
  }
  EXPECT_EQ(v.count(RadarRejectReason::kMalformed), 3u);
  RadarBeam b = GoodBeam(100, 1);
  b.azimuth_rad = std::nan("");
  EXPECT_EQ(v.Check(b).reason, RadarRejectReason::kMalformed);
}

TEST(BeamValidator, RejectsOutOfOrderAndDuplicatedStamps) {
  BeamValidator v(Wf());
  EXPECT_TRUE(v.Check(GoodBeam(1000, 1)).ok());
  auto dup = v.Check(GoodBeam(1000, 2));
  EXPECT_EQ(dup.reason, RadarRejectReason::kOutOfOrder);
  EXPECT_NE(dup.detail.find("duplicate"), std::string::npos);
  EXPECT_EQ(v.Check(GoodBeam(999, 3)).reason, RadarRejectReason::kOutOfOrder);
  EXPECT_TRUE(v.Check(GoodBeam(1001, 4)).ok());
  EXPECT_EQ(v.count(RadarRejectReason::kOutOfOrder), 2u);
  EXPECT_EQ(v.count(RadarRejectReason::kNone), 2u);
}

TEST(FirstInvalidPower, FindsFirstBadIndexAcrossBlocks) {
  std::vector<float> x(10000, 0.5f);
  EXPECT_EQ(FirstInvalidPower(x.data(), x.size()), -1);
  x[9000] = -1.0f;
  x[9500] = std::nanf("");
  EXPECT_EQ(FirstInvalidPower(x.data(), x.size()), 9000);
  x[4096] = std::nanf("");
  EXPECT_EQ(FirstInvalidPower(x.data(), x.size()), 4096);
}

}  // namespace
}  // namespace roamer::radar
