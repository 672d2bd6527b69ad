// Frames → host-stamped ImuSamples: start-up samples are held until the tick-unit check passes,
// a contradicting config publishes nothing, values survive within the quantisation.
#include <gtest/gtest.h>

#include "can_test_util.h"
#include "roamer/can/xsens_imu_pipeline.h"

namespace roamer::can {
namespace {

using testing::MakeSample;
using testing::Timed;

constexpr int64_t kT0 = 1'700'000'000'000'000'000LL;

std::vector<ImuOutput> Feed(XsensImuPipeline& p, const XsensCanConfig& cfg, int n,
                            uint32_t ticks_per_sample = 25) {
  std::vector<ImuOutput> out;
  for (int k = 0; k < n; ++k) {
    const auto frames = Timed(EncodeXsensSample(MakeSample(k, ticks_per_sample), cfg),
                              kT0 + k * 2'500'000LL + 300'000);
    for (const auto& f : frames) p.Push(f, &out);
  }
  return out;
}

TEST(XsensImuPipeline, EveryCompleteSampleIsPublishedWithSmoothStamps) {
  const XsensCanConfig cfg;
  XsensImuPipeline p(cfg, SensorClockParams{});
  const auto out = Feed(p, cfg, 1000);
  ASSERT_EQ(out.size(), 1000u);  // the 40 held during the check are released, not lost
  EXPECT_EQ(p.clock_state(), ClockState::kTracking);
  for (size_t k = 0; k < out.size(); ++k) {
    const XsensSample want = MakeSample(static_cast<uint32_t>(k));
    EXPECT_EQ(out[k].imu.seq, want.group_counter);
    EXPECT_EQ(out[k].sample_time_ticks, want.sample_time_ticks);
    EXPECT_LE((out[k].imu.accel_mps2 - want.accel_mps2).cwiseAbs().maxCoeff(), 0.5 / 256);
    EXPECT_LE((out[k].imu.gyro_radps - want.gyro_radps).cwiseAbs().maxCoeff(), 0.5 / 512);
    // Receive times here have no jitter: the stamp is the receive time of the SampleTime frame.
    EXPECT_NEAR(static_cast<double>(out[k].imu.stamp_ns - out[k].receive_stamp_ns), 0.0, 1000.0);
    if (k > 0) {
      EXPECT_EQ(out[k].imu.stamp_ns - out[k - 1].imu.stamp_ns, 2'500'000);
    }
  }
  EXPECT_EQ(p.counters().published, 1000u);
}

TEST(XsensImuPipeline, ContradictingConfigPublishesNothingAndSaysWhy) {
  XsensCanConfig cfg;
  cfg.output_rate_hz = 100.0;  // the sensor really sends 400 Hz (25 ticks per sample)
  XsensImuPipeline p(cfg, SensorClockParams{});
  const auto out = Feed(p, cfg, 400);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(p.clock_state(), ClockState::kRejected);
  EXPECT_NE(p.clock_reason().find("output_rate_hz 100"), std::string::npos) << p.clock_reason();
  EXPECT_EQ(p.counters().dropped_rejected, 400u);
}

TEST(XsensImuPipeline, StreamShorterThanTheCheckIsCountedUnchecked) {
  const XsensCanConfig cfg;
  XsensImuPipeline p(cfg, SensorClockParams{});
  EXPECT_TRUE(Feed(p, cfg, 10).empty());
  p.Flush();
  EXPECT_EQ(p.counters().dropped_unchecked, 10u);
}


// GIVEN samples at the int16 limits of the CAN fields (0x7FFF / 0x8000: 64 rad/s, 128 m/s²) or
// beyond the MTi-630's range (±2000 °/s, ±10 g) WHEN decoded THEN they are output with the clip
// bits of their axes set and counted, and the good samples around them are not flagged.
TEST(XsensImuPipeline, SaturatedAndOutOfRangeSamplesAreFlaggedClipped) {
  const XsensCanConfig cfg;
  const ImuNoiseSpec spec;  // datasheet ranges
  XsensImuPipeline p(cfg, SensorClockParams{}, spec);
  std::vector<ImuOutput> out;
  for (int k = 0; k < 200; ++k) {
    XsensSample s = MakeSample(k);
    if (k == 100) s.gyro_radps.z() = 100.0;       // beyond int16: encoded 0x7FFF
    if (k == 101) s.accel_mps2.x() = -200.0;      // beyond int16: encoded 0x8000
    if (k == 102) s.gyro_radps.y() = 40.0;        // within int16, beyond ±2000 °/s
    if (k == 103) s.accel_mps2.z() = 10.5 * 9.80665;  // beyond ±10 g
    if (k == 104) s.gyro_radps.x() = 34.0;        // inside the range: not flagged
    for (const auto& f : Timed(EncodeXsensSample(s, cfg), kT0 + k * 2'500'000LL + 300'000)) p.Push(f, &out);
  }
  ASSERT_EQ(out.size(), 200u);
  for (const auto& o : out) {
    const uint32_t clip = o.imu.status & kImuStatusClipMask;
    switch (o.imu.seq) {
      case 100: EXPECT_EQ(clip, 1u << 13) << "gyro z"; break;
      case 101: EXPECT_EQ(clip, 1u << 8) << "accel x"; break;
      case 102: EXPECT_EQ(clip, 1u << 12) << "gyro y"; break;
      case 103: EXPECT_EQ(clip, 1u << 10) << "accel z"; break;
      default: EXPECT_EQ(clip, 0u) << "sample " << o.imu.seq;
    }
    EXPECT_EQ(o.imu.status & ~kImuStatusClipMask, 0x3u);  // the sensor's own bits are kept
  }
  EXPECT_EQ(p.counters().flagged_clipped, 4u);
  EXPECT_EQ(p.counters().published, 200u);
}

}  // namespace
}  // namespace roamer::can
