#include <gtest/gtest.h>

#include "roamer/supervision/sensor_monitor.h"

using namespace roamer::supervision;

namespace {
constexpr int64_t kMs = 1000000;
struct LidarFeed {
  SensorMonitor m{"lidar", SensorMonitorParams{0.25, 5, 1.0}};
  int64_t t = 0;
  // Runs n LiDAR periods of 100 ms with ticks every 10 ms; messages only if `publish`.
  void Run(int periods, bool publish) {
    for (int i = 0; i < periods * 10; ++i) {
      t += 10 * kMs;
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
  const int64_t last_msg = f.t - 90 * kMs;  // last message was at the start of the last period
  f.Run(3, false);
  ASSERT_EQ(f.m.state(), SensorHealth::kDropout);
  // Detected within one tick after the 0.25 s timeout.
  EXPECT_LE(f.m.since_ns() - last_msg, 260 * kMs);
  EXPECT_GT(f.m.since_ns() - last_msg, 250 * kMs);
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
