#include <gtest/gtest.h>

#include "roamer/core/time.h"
#include "roamer/supervision/sensor_monitor.h"

using namespace roamer::supervision;

namespace {
using roamer::kNsPerMs;
struct LidarFeed {
  SensorMonitor m{"lidar", SensorMonitorParams{0.25, 5, 1.0}};
  int64_t t = 0;
  // Runs n LiDAR periods of 100 ms with ticks every 10 ms; messages only if `publish`.
  void Run(int periods, bool publish) {
    for (int i = 0; i < periods * 10; ++i) {
      t += 10 * kNsPerMs;
      if (publish && i % 10 == 0) m.OnMessage(t);
      m.Tick(t);
    }
  }
};
}  // namespace

TEST(SensorMonitor, OkThenDropoutWithinTimeoutThenRecoveringThenOk) {
  LidarFeed f;
  f.Run(12, true);
  EXPECT_EQ(f.m.state(), SensorHealth::kOk);
  EXPECT_NEAR(f.m.rate_hz(), 10.0, 1.0);
  const int64_t last_msg = f.t - 90 * kNsPerMs;  // last message was at the start of the last period
  f.Run(3, false);
  ASSERT_EQ(f.m.state(), SensorHealth::kDropout);
  // Detected within one tick after the 0.25 s timeout.
  EXPECT_LE(f.m.since_ns() - last_msg, 260 * kNsPerMs);
  EXPECT_GT(f.m.since_ns() - last_msg, 250 * kNsPerMs);
  f.Run(1, true);
  EXPECT_EQ(f.m.state(), SensorHealth::kRecovering);
  f.Run(5, true);
  EXPECT_EQ(f.m.state(), SensorHealth::kOk);
}

TEST(SensorMonitor, LivelinessLossIsAnImmediateDropout) {
  LidarFeed f;
  f.Run(10, true);
  f.m.OnLiveliness(false, f.t);
  EXPECT_EQ(f.m.state(), SensorHealth::kDropout);
  EXPECT_EQ(f.m.reason(), "writer lost liveliness");
}

TEST(SensorMonitor, IrregularMessagesDoNotRecover) {
  LidarFeed f;
  f.Run(10, true);
  f.Run(5, false);
  ASSERT_EQ(f.m.state(), SensorHealth::kDropout);
  for (int k = 0; k < 4; ++k) {  // one message every 0.4 s: each re-enters recovering, then drops
    f.Run(1, true);
    f.Run(3, false);
    EXPECT_EQ(f.m.state(), SensorHealth::kDropout);
  }
}

TEST(SensorMonitor, DegradedHoldsUntilClearedThenRecovers) {
  LidarFeed f;
  f.Run(10, true);
  f.m.SetDegraded(true, "lidar implies 2.0 m/s, radar 8.0 m/s", f.t);
  f.Run(10, true);
  EXPECT_EQ(f.m.state(), SensorHealth::kDegraded);
  f.m.SetDegraded(false, "", f.t);
  EXPECT_EQ(f.m.state(), SensorHealth::kRecovering);
  f.Run(6, true);
  EXPECT_EQ(f.m.state(), SensorHealth::kOk);
}

// ---- late versus silent (sensor_monitor.h)
namespace {
/// A radar-like feed: a message every 10 ms with a given lag behind its stamp, ticks every 5 ms.
struct StampedFeed {
  SensorMonitor m{"radar", SensorMonitorParams{0.2, 10, 1.0, 0.4, 1.0}};
  int64_t t = 0;
  void Run(int ms, bool publish, int64_t lag_ns) {
    for (int i = 0; i < ms / 5; ++i) {
      t += 5 * kNsPerMs;
      if (publish && i % 2 == 0) m.OnMessage(t, t - lag_ns);
      m.Tick(t);
    }
  }
};
}  // namespace

TEST(SensorMonitorLate, LateButArrivingSamplesAreLateNotDropoutAndRecover) {
  StampedFeed f;
  f.Run(500, true, 20 * kNsPerMs);
  ASSERT_EQ(f.m.state(), SensorHealth::kOk);
  // GIVEN the samples keep arriving but 0.6 s after their sample time (a starved driver)
  f.Run(500, true, 600 * kNsPerMs);
  // THEN the sensor is late, not a dropout, and its lag is reported
  EXPECT_EQ(f.m.state(), SensorHealth::kLate);
  EXPECT_NEAR(f.m.lag_s(), 0.6, 1e-9);
  EXPECT_EQ(f.m.silent_count(), 0u);
  EXPECT_EQ(f.m.late_count(), 1u);
  EXPECT_NE(f.m.reason().find("after their sample time"), std::string::npos);
  // WHEN they are on time again THEN OK after recover_count timely messages
  f.Run(200, true, 20 * kNsPerMs);
  EXPECT_EQ(f.m.state(), SensorHealth::kOk);
}

TEST(SensorMonitorLate, ALateSensorGoingQuietIsSilentOnlyAfterTheSilentTimeout) {
  StampedFeed f;
  f.Run(300, true, 20 * kNsPerMs);
  f.Run(300, true, 600 * kNsPerMs);
  ASSERT_EQ(f.m.state(), SensorHealth::kLate);
  const int64_t last = f.t - 5 * kNsPerMs;
  // GIVEN nothing arrives any more: beyond timeout_s (0.2 s) it stays late ...
  f.Run(600, false, 0);
  EXPECT_EQ(f.m.state(), SensorHealth::kLate);
  EXPECT_NE(f.m.reason().find("samples were late"), std::string::npos);
  // ... and beyond silent_timeout_s (1 s) it is a dropout (silent)
  f.Run(500, false, 0);
  ASSERT_EQ(f.m.state(), SensorHealth::kDropout);
  EXPECT_GT(f.m.since_ns() - last, 1000 * kNsPerMs);
  EXPECT_LE(f.m.since_ns() - last, 1010 * kNsPerMs);
  EXPECT_EQ(f.m.silent_count(), 1u);
  EXPECT_NE(f.m.reason().find("silent"), std::string::npos);
}

TEST(SensorMonitorLate, AnOnTimeSensorGoingQuietIsStillADropoutAtTimeout) {
  StampedFeed f;
  f.Run(500, true, 20 * kNsPerMs);
  const int64_t last = f.t - 5 * kNsPerMs;
  f.Run(300, false, 0);
  ASSERT_EQ(f.m.state(), SensorHealth::kDropout);
  EXPECT_LE(f.m.since_ns() - last, 210 * kNsPerMs);
  EXPECT_EQ(f.m.late_count(), 0u);
}

TEST(SensorMonitorLate, OnAStarvedHostSilenceIsLateFirst) {
  StampedFeed f;
  f.Run(500, true, 20 * kNsPerMs);
  // GIVEN the caller says the host is starved (its own loop ran late) and nothing arrives for 0.5 s
  f.m.SetHostStarved(true);
  f.Run(500, false, 0);
  EXPECT_EQ(f.m.state(), SensorHealth::kLate);
  EXPECT_NE(f.m.reason().find("host starved"), std::string::npos);
  // WHEN the delayed burst arrives (sampled during the silence) THEN late, then OK once on time
  f.Run(100, true, 450 * kNsPerMs);
  EXPECT_EQ(f.m.state(), SensorHealth::kLate);
  f.m.SetHostStarved(false);
  f.Run(200, true, 20 * kNsPerMs);
  EXPECT_EQ(f.m.state(), SensorHealth::kOk);
  EXPECT_EQ(f.m.silent_count(), 0u);
}

TEST(SensorMonitorLate, SamplesFromTheSilenceTurnADropoutIntoLate) {
  StampedFeed f;
  f.Run(500, true, 20 * kNsPerMs);
  f.Run(600, false, 0);
  ASSERT_EQ(f.m.state(), SensorHealth::kDropout);
  // The "silence" was a 0.5 s delay: its samples (sampled after the last one before it) arrive now
  f.Run(20, true, 500 * kNsPerMs);
  EXPECT_EQ(f.m.state(), SensorHealth::kLate);
  EXPECT_NE(f.m.reason().find("the silence was lateness"), std::string::npos);
}

TEST(SensorMonitorLate, ParamsAreChecked) {
  SensorMonitorParams p;
  EXPECT_TRUE(p.Validate().ok);
  p.silent_timeout_s = p.timeout_s / 2;
  EXPECT_FALSE(p.Validate().ok);
  p = SensorMonitorParams{};
  p.late_lag_s = 0.0;
  EXPECT_FALSE(p.Validate().ok);
}
