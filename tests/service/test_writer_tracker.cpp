// WriterTracker (no DDS): live writers per key, goodbyes, staleness, duplicates.
#include <gtest/gtest.h>

#include "roamer/service/writer_tracker.h"

namespace roamer::service {
namespace {

constexpr int64_t kS = 1'000'000'000;

TEST(WriterTracker, TwoLiveWritersUnderOneKeyAreADuplicate) {
  WriterTracker t(3 * kS);
  t.Seen("fusion_smoother", 1, 10 * kS, "pid 10");
  t.Seen("fusion_smoother", 1, 11 * kS, "pid 10");  // the same writer again: still one
  t.Seen("supervisor", 7, 11 * kS, "pid 30");
  EXPECT_EQ(t.Live("fusion_smoother", 11 * kS), 1);
  EXPECT_TRUE(t.Duplicated(11 * kS).empty());
  t.Seen("fusion_smoother", 2, 11 * kS, "pid 20");
  EXPECT_EQ(t.Live("fusion_smoother", 11 * kS), 2);
  EXPECT_EQ(t.Concurrent("fusion_smoother", 11 * kS), 2);
  EXPECT_EQ(t.Live("fusion_smoother", 11 * kS, /*self=*/1), 1);
  EXPECT_EQ(t.LiveDetails("fusion_smoother", 11 * kS, 1), (std::vector<std::string>{"pid 20"}));
  EXPECT_EQ(t.Duplicated(11 * kS), (std::vector<std::string>{"fusion_smoother"}));
}

// GIVEN a service killed (no goodbye) and restarted 0.5 s later WHEN both are still within the
// stale time THEN it is no duplicate: the new writer started after the old one's last sample.
TEST(WriterTracker, ARestartIsNoDuplicate) {
  WriterTracker t(3 * kS);
  for (int k = 0; k <= 10; ++k) t.Seen("fusion_smoother", 1, k * kS);
  for (int k = 0; k < 3; ++k) t.Seen("fusion_smoother", 2, 10 * kS + kS / 2 + k * kS);
  EXPECT_EQ(t.Live("fusion_smoother", 12 * kS), 2);
  EXPECT_EQ(t.Concurrent("fusion_smoother", 12 * kS), 0);
  EXPECT_TRUE(t.Duplicated(12 * kS).empty());
  // A third instance started beside the restarted one is.
  t.Seen("fusion_smoother", 3, 12 * kS);
  t.Seen("fusion_smoother", 2, 12 * kS + kS / 2);
  EXPECT_EQ(t.Concurrent("fusion_smoother", 12 * kS + kS / 2), 2);
  EXPECT_EQ(t.Duplicated(12 * kS + kS / 2), (std::vector<std::string>{"fusion_smoother"}));
}

TEST(WriterTracker, GoodbyeAndSilenceEndADuplicate) {
  WriterTracker t(3 * kS);
  t.Seen("radar_driver", 1, 10 * kS);
  t.Seen("radar_driver", 2, 10 * kS);
  t.Gone("radar_driver", 2);  // a clean stop says so
  EXPECT_EQ(t.Live("radar_driver", 10 * kS), 1);
  t.Seen("radar_driver", 3, 10 * kS);
  t.Seen("radar_driver", 1, 14 * kS);
  // Writer 3 (killed, no goodbye) is silent for 4 s > 3 s: no longer live, then forgotten.
  EXPECT_EQ(t.Live("radar_driver", 14 * kS), 1);
  EXPECT_TRUE(t.Duplicated(14 * kS).empty());
  t.Prune(14 * kS);
  EXPECT_EQ(t.LiveDetails("radar_driver", 14 * kS).size(), 1u);
  EXPECT_EQ(t.Live("radar_driver", 18 * kS), 0);  // and at last writer 1 too
  t.Gone("unknown", 9);  // harmless
}

}  // namespace
}  // namespace roamer::service
