#include <gtest/gtest.h>

#include "roamer/formats/tum.h"

using namespace roamer;
using namespace roamer::formats;

TEST(Tum, ParsesAndFormatsRoundTrip) {
  TumPose p;
  bool data = false;
  ASSERT_TRUE(ParseTumLine("1700000000.100000000 1.5 -2 3 0 0 0.7071067811865476 0.7071067811865476", &p, &data));
  ASSERT_TRUE(data);
  EXPECT_EQ(p.stamp_ns, 1700000000100000000LL);
  TumPose q;
  ASSERT_TRUE(ParseTumLine(FormatTumLine(p), &q, &data));
  EXPECT_EQ(q.stamp_ns, p.stamp_ns);
  EXPECT_LT((q.pose.p - p.pose.p).norm(), 1e-6);
  EXPECT_LT(LogSO3(q.pose.R.transpose() * p.pose.R).norm(), 1e-8);
}

TEST(Tum, RejectsMalformedLines) {
  TumPose p;
  bool data = true;
  EXPECT_TRUE(ParseTumLine("# comment", &p, &data));
  EXPECT_FALSE(data);
  EXPECT_TRUE(ParseTumLine("   ", &p, &data));
  EXPECT_FALSE(ParseTumLine("1 2 3", &p, &data));
  EXPECT_FALSE(ParseTumLine("1 2 3 4 0 0 0 1 9", &p, &data));
  EXPECT_FALSE(ParseTumLine("1 2 x 4 0 0 0 1", &p, &data));
  EXPECT_FALSE(ParseTumLine("1 2 3 4 0 0 0 nan", &p, &data));
  EXPECT_FALSE(ParseTumLine("1 2 3 4 0 0 0 2", &p, &data));  // non-unit quaternion
  EXPECT_FALSE(ParseTumLine("1 2 3 4 0 0 0 1x", &p, &data));
}

TEST(Tum, RejectsStampsBeyondInt64Nanoseconds) {
  // A stamp of 1e28 s once became an arbitrary int64 (llround out of range), found by fuzz_tum_line.
  TumPose p;
  bool data = true;
  const Status s = ParseTumLine("1e28 2 9 3 0 0 1 0", &p, &data);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("int64"), std::string::npos) << s.reason;
  EXPECT_TRUE(ParseTumLine("9100000000 2 9 3 0 0 1 0", &p, &data));  // year 2258: still fits
  EXPECT_EQ(p.stamp_ns, 9100000000LL * 1000000000LL);
}
