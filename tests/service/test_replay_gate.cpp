// ReplayGate: the start hold (match + settle, or the timeout) and the stop after the end.
#include <gtest/gtest.h>

#include "roamer/service/replay_gate.h"

namespace roamer::service {
namespace {

constexpr int64_t kS = 1'000'000'000;

// GIVEN no wait WHEN polled THEN it runs at once and never holds.
TEST(ReplayGate, NoWaitRunsAtOnce) {
  ReplayGate g({0.0, true}, 10 * kS);
  EXPECT_FALSE(g.holding());
  EXPECT_EQ(g.Poll(10 * kS, 0), ReplayPhase::kRun);
}

// GIVEN a wait WHEN a reader matches THEN the start waits kSettleNs after the match, is reported
// once (kStart), then runs.
TEST(ReplayGate, HoldsUntilAMatchHasSettled) {
  const int64_t t0 = 5 * kS;
  ReplayGate g({15.0, true}, t0);
  EXPECT_EQ(g.Poll(t0 + kS, 0), ReplayPhase::kHold);
  EXPECT_EQ(g.Poll(t0 + 2 * kS, 1), ReplayPhase::kHold);  // matched now: settling
  EXPECT_EQ(g.Poll(t0 + 2 * kS + ReplayGate::kSettleNs - 1, 1), ReplayPhase::kHold);
  EXPECT_EQ(g.Poll(t0 + 2 * kS + ReplayGate::kSettleNs, 1), ReplayPhase::kStart);
  EXPECT_FALSE(g.holding());
  EXPECT_EQ(g.Poll(t0 + 3 * kS, 0), ReplayPhase::kRun);
}

// GIVEN a wait and no reader WHEN the wait is over THEN it starts anyway.
TEST(ReplayGate, StartsAfterTheWaitWithoutReaders) {
  ReplayGate g({2.0, true}, 0);
  EXPECT_EQ(g.Poll(2 * kS, 0), ReplayPhase::kHold);
  EXPECT_EQ(g.Poll(2 * kS + 1, 0), ReplayPhase::kStart);
}

// GIVEN stop_at_end WHEN the source ends THEN the stop comes with End()'s code after the linger,
// and a second End() does not move it.
TEST(ReplayGate, StopsAfterTheLingerWithTheEndCode) {
  ReplayGate g({0.0, true}, 0);
  EXPECT_FALSE(g.StopNow(100 * kS).has_value());  // not ended
  g.End(10 * kS, 2);
  g.End(20 * kS, 0);
  EXPECT_TRUE(g.ended());
  EXPECT_FALSE(g.StopNow(10 * kS + ReplayGate::kLingerAfterEndNs).has_value());
  ASSERT_TRUE(g.StopNow(10 * kS + ReplayGate::kLingerAfterEndNs + 1).has_value());
  EXPECT_EQ(*g.StopNow(10 * kS + ReplayGate::kLingerAfterEndNs + 1), 2);
}

// GIVEN stop_at_end false WHEN the source ends THEN the service never stops by itself.
TEST(ReplayGate, KeepsRunningWithoutStopAtEnd) {
  ReplayGate g({0.0, false}, 0);
  g.End(kS);
  EXPECT_TRUE(g.ended());
  EXPECT_FALSE(g.StopNow(1000 * kS).has_value());
}

}  // namespace
}  // namespace roamer::service
