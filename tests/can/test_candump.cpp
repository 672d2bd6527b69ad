// candump log lines: every frame kind round-trips, every malformed case is rejected with a reason.
#include <gtest/gtest.h>

#include "roamer/can/candump.h"

namespace roamer::can {
namespace {

TEST(Candump, ParsesClassicStandardFrame) {
  TimedFrame f;
  ASSERT_TRUE(ParseCandumpLine("(1700000000.000100) can0 034#0000FF0009CF", &f).ok);
  EXPECT_EQ(f.stamp_ns, 1'700'000'000'000'100'000LL);
  EXPECT_EQ(f.iface, "can0");
  EXPECT_EQ(f.frame.id, 0x034u);
  EXPECT_FALSE(f.frame.extended || f.frame.rtr || f.frame.error || f.frame.fd);
  ASSERT_EQ(f.frame.len, 6);
  const uint8_t want[6] = {0x00, 0x00, 0xFF, 0x00, 0x09, 0xCF};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.frame.data[i], want[i]);
}

TEST(Candump, RoundTripsEveryFrameKind) {
  const char* lines[] = {
      "(1700000000.000100) can0 034#0000FF0009CF",
      "(0000000001.999999) vcan12 1234ABCD#11223344",
      "(1700000000.000100) can0 123#",
      "(1700000000.000100) can0 123#R",
      "(1700000000.000100) can0 123#R5",
      "(1700000000.000100) can0 00000123#R",
      "(1700000000.000100) can1 123##1AABBCCDDEEFF0011",
      "(1700000000.000100) can1 12345678##300112233445566778899AABB",
      "(1700000000.000100) can0 20000044#0004000000000000",
  };
  for (const char* line : lines) {
    TimedFrame f;
    const Status st = ParseCandumpLine(line, &f);
    ASSERT_TRUE(st.ok) << line << ": " << st.reason;
    EXPECT_EQ(FormatCandumpLine(f), line);
  }
}

TEST(Candump, FlagsAndSpecialFrames) {
  TimedFrame f;
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 123#R5", &f).ok);
  EXPECT_TRUE(f.frame.rtr);
  EXPECT_EQ(f.frame.len, 5);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 20000044#0004000000000000", &f).ok);
  EXPECT_TRUE(f.frame.error);
  EXPECT_EQ(f.frame.id, 0x44u);  // CAN_ERR_CRTL | CAN_ERR_BUSOFF
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 123##5"
                               "00112233445566778899AABB",
                               &f)
                  .ok);
  EXPECT_TRUE(f.frame.fd);
  EXPECT_EQ(f.frame.fd_flags, 5);
  EXPECT_EQ(f.frame.len, 12);
  // Optional separators, lower-case hex, CRLF, a candump -x direction token, len8_dlc suffix.
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 034#00.00.ff.00.09.cf\r\n", &f).ok);
  EXPECT_EQ(f.frame.len, 6);
  EXPECT_EQ(f.frame.data[5], 0xCF);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 034#0011 R", &f).ok);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 034#0011223344556677_9", &f).ok);
  EXPECT_EQ(f.frame.len, 8);
}

TEST(Candump, FormatRoundsToMicroseconds) {
  TimedFrame f;
  f.iface = "can0";
  f.frame.id = 5;
  f.stamp_ns = 1'999'999'600;  // 1.9999996 s → 2.000000
  EXPECT_EQ(FormatCandumpLine(f), "(0000000002.000000) can0 005#");
  f.stamp_ns = 1'000'000'499;
  EXPECT_EQ(FormatCandumpLine(f), "(0000000001.000000) can0 005#");
}

struct BadLine {
  const char* line;
  const char* reason_fragment;
};

TEST(Candump, RejectsMalformedLinesWithReasons) {
  const BadLine bad[] = {
      {"", "empty line"},
      {"   \r\n", "empty line"},
      {"1700000000.000100 can0 034#00", "expected '('"},
      {"(1700000000.000100 can0 034#00", "closing ')'"},
      {"(1700000000) can0 034#00", "no '.'"},
      {"(.000100) can0 034#00", "no seconds"},
      {"(1700000000.0001) can0 034#00", "6 fractional digits"},
      {"(1700000000.0001000) can0 034#00", "6 fractional digits"},
      {"(17000x0000.000100) can0 034#00", "non-digit in seconds"},
      {"(1700000000.00a100) can0 034#00", "non-digit in microseconds"},
      {"(99999999999.000000) can0 034#00", "seconds too large"},
      {"(9999999999.000000) can0 034#00", "seconds too large"},
      {"(1700000000.000100)can0 034#00", "whitespace after the timestamp"},
      {"(1700000000.000100) can0", "missing frame"},
      {"(1700000000.000100) averyveryverylongname 034#00", "longer than 15"},
      {"(1700000000.000100) can0 03400", "no '#'"},
      {"(1700000000.000100) can0 34#00", "3 (11-bit) or 8 (29-bit)"},
      {"(1700000000.000100) can0 0034#00", "3 (11-bit) or 8 (29-bit)"},
      {"(1700000000.000100) can0 03G#00", "not hexadecimal"},
      {"(1700000000.000100) can0 800#00", "exceeds 11 bits"},
      {"(1700000000.000100) can0 40000000#00", "exceeds 29 bits"},
      {"(1700000000.000100) can0 A0000000#00", "EFF/RTR bits"},
      {"(1700000000.000100) can0 034#0", "odd number"},
      {"(1700000000.000100) can0 034#000", "odd number"},
      {"(1700000000.000100) can0 034#0G", "not hexadecimal"},
      {"(1700000000.000100) can0 034#001122334455667788", "more than 8"},
      {"(1700000000.000100) can0 034#R9", "DLC must be 0..8"},
      {"(1700000000.000100) can0 034#R12", "trailing data"},
      {"(1700000000.000100) can0 034##", "no flags nibble"},
      {"(1700000000.000100) can0 034##G00", "not hex"},
      {"(1700000000.000100) can0 034##0001122334455667788", "not a valid FD length"},
      {"(1700000000.000100) can0 20000004##000", "cannot be CAN FD"},
      {"(1700000000.000100) can0 20000004#R", "cannot be a remote"},
      {"(1700000000.000100) can0 034#0011_9", "'_<dlc>'"},
      {"(1700000000.000100) can0 034#00 extra", "unexpected text"},
  };
  for (const BadLine& b : bad) {
    TimedFrame f;
    const Status st = ParseCandumpLine(b.line, &f);
    EXPECT_FALSE(st.ok) << "accepted: " << b.line;
    EXPECT_NE(st.reason.find(b.reason_fragment), std::string::npos)
        << "line '" << b.line << "' gave reason '" << st.reason << "', expected '"
        << b.reason_fragment << "'";
  }
}

TEST(Candump, TruncatedLinesNeverCrashAndAreRejectedOrValid) {
  // Every prefix of a valid line either parses or gives a reason (truncated files end mid-line).
  const std::string line = "(1700000000.000100) can0 12345678##300112233445566778899AABB";
  for (size_t n = 0; n <= line.size(); ++n) {
    TimedFrame f;
    const Status st = ParseCandumpLine(line.substr(0, n), &f);
    if (!st.ok) {
      EXPECT_FALSE(st.reason.empty()) << n;
    }
  }
}

}  // namespace
}  // namespace roamer::can
