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

}  // namespace
}  // namespace roamer::can
