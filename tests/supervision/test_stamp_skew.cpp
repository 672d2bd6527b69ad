// GIVEN a 10 Hz LiDAR stream with 100 ms latency on the IMU clock WHEN its host's clock is in step,
// ahead or behind THEN the stamp check reports the median lag and flags only the skewed cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "roamer/core/time.h"
#include "roamer/supervision/stamp_skew.h"

using namespace roamer::supervision;

namespace {
using roamer::kNsPerMs;

// 4 s of LiDAR: true latency 100 ms ± 20 ms (fixed seed), stamps offset by `clock_offset_ms` (the
// stamp host's clock minus the IMU host's), and one 900 ms straggler a second (retransmissions).
// Samples are added in order of arrival, as a reader receives them. `in_window` counts the
// arrivals within the 2 s before the last.
StampSkew Feed(double clock_offset_ms, int64_t* now, int* in_window = nullptr) {
  StampSkew s("lidar", StampSkewParams{});
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> jitter(-20 * kNsPerMs, 20 * kNsPerMs);
  std::vector<std::pair<int64_t, int64_t>> arrival_stamp;
  for (int i = 0; i < 40; ++i) {
    const int64_t t_sample = i * 100 * kNsPerMs;
    const int64_t arrival = t_sample + 100 * kNsPerMs + jitter(rng) + (i % 10 == 5 ? 800 * kNsPerMs : 0);
    arrival_stamp.emplace_back(arrival, t_sample + static_cast<int64_t>(clock_offset_ms * kNsPerMs));
  }
  std::sort(arrival_stamp.begin(), arrival_stamp.end());
  for (const auto& [arrival, stamp] : arrival_stamp) s.Add(stamp, arrival);
  *now = arrival_stamp.back().first;
  if (in_window) {
    *in_window = 0;
    for (const auto& a : arrival_stamp) *in_window += a.first >= *now - 2000 * kNsPerMs;
  }
  return s;
}
}  // namespace

TEST(StampSkew, InStepClocksGiveTheLatencyAndNoFlag) {
  int64_t now = 0;
  int in_window = 0;
  auto s = Feed(0.0, &now, &in_window);
  const auto v = s.Evaluate(now);
  ASSERT_TRUE(v);
  EXPECT_NEAR(v->median_lag_s, 0.100, 0.025);  // the stragglers do not move the median
  EXPECT_FALSE(v->skewed);
  EXPECT_TRUE(v->reason.empty());
  EXPECT_EQ(v->samples, in_window);
  EXPECT_GE(in_window, 15);  // 2 s of a 10 Hz stream before the last arrival (a straggler)
}

TEST(StampSkew, ClockAheadIsFlaggedAsSamplesFromTheFuture) {
  int64_t now = 0;
  auto s = Feed(250.0, &now);  // stamps 250 ms ahead: lag = 100 − 250 = −150 ms
  const auto v = s.Evaluate(now);
  ASSERT_TRUE(v);
  EXPECT_NEAR(v->median_lag_s, -0.150, 0.025);
  EXPECT_TRUE(v->skewed);
  EXPECT_NE(v->reason.find("ahead of the IMU clock"), std::string::npos) << v->reason;
}

TEST(StampSkew, ClockBehindBeyondTheLatencyBoundIsFlagged) {
  int64_t now = 0;
  auto s = Feed(-600.0, &now);  // lag 700 ms > max_lag_s 0.5
  const auto v = s.Evaluate(now);
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->skewed);
  EXPECT_NE(v->reason.find("behind the IMU clock"), std::string::npos) << v->reason;
  // 300 ms behind stays within the latency bound: this check cannot tell it from latency.
  auto within = Feed(-300.0, &now);
  EXPECT_FALSE(within.Evaluate(now)->skewed);
}

TEST(StampSkew, NoVerdictWithoutEnoughRecentSamples) {
  int64_t now = 0;
  auto s = Feed(250.0, &now);
  EXPECT_FALSE(s.Evaluate(now + 10'000 * kNsPerMs));  // 10 s later the window is empty (a dropout)
  StampSkew fresh("radar", StampSkewParams{});
  fresh.Add(0, 10 * kNsPerMs);
  EXPECT_FALSE(fresh.Evaluate(10 * kNsPerMs));
}

TEST(StampSkew, ParamsValidation) {
  EXPECT_TRUE(StampSkewParams{}.Validate());
  EXPECT_FALSE((StampSkewParams{0.0, 10, 0.02, 0.5}.Validate()));
  EXPECT_FALSE((StampSkewParams{2.0, 0, 0.02, 0.5}.Validate()));
  EXPECT_FALSE((StampSkewParams{2.0, 10, -0.1, 0.5}.Validate()));
  EXPECT_FALSE((StampSkewParams{2.0, 10, 0.02, 0.0}.Validate()));
}
