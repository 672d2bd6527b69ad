#include <gtest/gtest.h>

#include "roamer/core/time.h"
#include "roamer/supervision/lidar_consistency.h"

using namespace roamer::supervision;

namespace {
using roamer::kNsPerMs;
// Feeds `seconds` of a vehicle at `v_true` whose LiDAR reports `lidar_scale` of its motion.
void Drive(LidarConsistency* c, int64_t* t, double seconds, double v_true, double lidar_scale,
           bool radar = true) {
  const int steps = static_cast<int>(seconds * 100);
  for (int i = 0; i < steps; ++i) {
    *t += 10 * kNsPerMs;
    if (i % 10 == 0) c->AddLidarStep(*t - 100 * kNsPerMs, *t, v_true * lidar_scale * 0.1);
    if (radar && i % 2 == 0) c->AddRadarForwardSpeed(*t, v_true + ((i / 2) % 3 - 1) * 0.1);
    c->AddEstimatorForwardSpeed(*t, v_true);
    c->Evaluate(*t);
  }
}
}  // namespace

TEST(LidarConsistency, ConsistentOdometryIsNotDegraded) {
  LidarConsistency c({});
  int64_t t = 0;
  Drive(&c, &t, 10.0, 10.0, 1.02);
  EXPECT_FALSE(c.degraded());
}

TEST(LidarConsistency, UnderReportingOdometryIsFlaggedAfterHoldAndClearedAfter) {
  LidarConsistency c({});
  int64_t t = 0;
  Drive(&c, &t, 5.0, 10.0, 1.0);
  Drive(&c, &t, 0.9, 10.0, 0.5);   // inside window + hold: not yet
  EXPECT_FALSE(c.degraded());
  Drive(&c, &t, 2.0, 10.0, 0.5);
  EXPECT_TRUE(c.degraded());
  EXPECT_NE(c.reason().find("radar"), std::string::npos);
  Drive(&c, &t, 1.5, 10.0, 1.0);   // consistent but not for clear_s yet
  EXPECT_TRUE(c.degraded());
  Drive(&c, &t, 2.5, 10.0, 1.0);
  EXPECT_FALSE(c.degraded());
}

TEST(LidarConsistency, FrozenOdometryWithoutRadarUsesEstimator) {
  LidarConsistency c({});
  int64_t t = 0;
  Drive(&c, &t, 3.0, 8.0, 1.0, false);
  Drive(&c, &t, 3.0, 8.0, 0.0, false);
  EXPECT_TRUE(c.degraded());
  EXPECT_NE(c.reason().find("estimator"), std::string::npos);
}

TEST(LidarConsistency, AtRestSmallNoiseIsFine) {
  LidarConsistency c({});
  int64_t t = 0;
  Drive(&c, &t, 5.0, 0.0, 1.0);
  EXPECT_FALSE(c.degraded());
}
