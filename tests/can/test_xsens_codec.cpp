// Xsens single-frame encoding/decoding against hand-made frames and a worked example decoded by hand.
#include <gtest/gtest.h>

#include "roamer/can/candump.h"
#include "roamer/can/xsens.h"

namespace roamer::can {
namespace {

TimedFrame MustParse(const std::string& line) {
  TimedFrame f;
  const Status st = ParseCandumpLine(line, &f);
  EXPECT_TRUE(st.ok) << line << ": " << st.reason;
  return f;
}

TEST(XsensCodec, WorkedExampleAcceleration) {
  // GIVEN the worked example frame 034#0000FF0009CF
  const TimedFrame tf = MustParse("(1700000000.000100) can0 034#0000FF0009CF");
  const XsensCanConfig cfg;
  // WHEN it is classified and decoded
  const XsensMessage m = ClassifyXsensFrame(tf.frame, cfg);
  ASSERT_EQ(m, XsensMessage::kAcceleration);
  XsensSample s;
  ASSERT_TRUE(DecodeXsensFrame(tf.frame, m, cfg, &s).ok);
  // THEN the specific force is (0, -1.0, 9.80859375) m/s² exactly (0x09CF = 2511 = 9.80859375·256)
  EXPECT_EQ(s.accel_mps2.x(), 0.0);
  EXPECT_EQ(s.accel_mps2.y(), -1.0);
  EXPECT_EQ(s.accel_mps2.z(), 9.80859375);
}

TEST(XsensCodec, EncodeWorkedExampleAndOrder) {
  XsensSample s;
  s.sample_time_ticks = 0x01020304;
  s.group_counter = 0xBEEF;
  s.status = 0x80000001;
  s.accel_mps2 = Vec3(0.0, -1.0, 9.80859375);
  s.gyro_radps = Vec3(1.0, -0.5, 0.001);
  const XsensCanConfig cfg;
  const auto frames = EncodeXsensSample(s, cfg);
  ASSERT_EQ(frames.size(), 5u);
  TimedFrame tf{1'700'000'000'000'100'000LL, "can0", frames[4]};
  EXPECT_EQ(FormatCandumpLine(tf), "(1700000000.000100) can0 034#0000FF0009CF");
  tf.frame = frames[0];
  EXPECT_EQ(FormatCandumpLine(tf), "(1700000000.000100) can0 005#01020304");
  tf.frame = frames[1];
  EXPECT_EQ(FormatCandumpLine(tf), "(1700000000.000100) can0 006#BEEF");
  tf.frame = frames[2];
  EXPECT_EQ(FormatCandumpLine(tf), "(1700000000.000100) can0 011#80000001");
  // 1.0 rad/s = 512 LSB = 0x0200, -0.5 = -256 = 0xFF00, 0.001·512 = 0.512 → rounds to 1.
  tf.frame = frames[3];
  EXPECT_EQ(FormatCandumpLine(tf), "(1700000000.000100) can0 032#0200FF000001");
}

TEST(XsensCodec, QuantisationRoundsAndSaturates) {
  XsensSample s;
  s.accel_mps2 = Vec3(1000.0, -1000.0, 1.5 / 256.0);  // ±1000 m/s² exceeds ±128 m/s² range
  s.gyro_radps = Vec3(std::nan(""), -2.4 / 512.0, 2.6 / 512.0);
  const XsensCanConfig cfg;
  const auto frames = EncodeXsensSample(s, cfg);
  XsensSample d;
  ASSERT_TRUE(DecodeXsensFrame(frames[4], XsensMessage::kAcceleration, cfg, &d).ok);
  ASSERT_TRUE(DecodeXsensFrame(frames[3], XsensMessage::kRateOfTurn, cfg, &d).ok);
  EXPECT_EQ(d.accel_mps2.x(), 32767.0 / 256.0);
  EXPECT_EQ(d.accel_mps2.y(), -32768.0 / 256.0);
  EXPECT_EQ(d.accel_mps2.z(), 2.0 / 256.0);  // 1.5 rounds away from zero
  EXPECT_EQ(d.gyro_radps.x(), 0.0);          // NaN encodes as 0
  EXPECT_EQ(d.gyro_radps.y(), -2.0 / 512.0);
  EXPECT_EQ(d.gyro_radps.z(), 3.0 / 512.0);
}

TEST(XsensCodec, RoundTripWithinHalfLsb) {
  const XsensCanConfig cfg;
  XsensSample s;
  s.sample_time_ticks = 4'294'967'295u;
  s.group_counter = 65535;
  s.status = 0x12345678;
  s.accel_mps2 = Vec3(0.123, -9.81, 3.3333);
  s.gyro_radps = Vec3(-0.7, 0.0123, 2.5);
  XsensSample d;
  for (const CanFrame& f : EncodeXsensSample(s, cfg)) {
    const XsensMessage m = ClassifyXsensFrame(f, cfg);
    ASSERT_NE(m, XsensMessage::kUnknown);
    ASSERT_TRUE(DecodeXsensFrame(f, m, cfg, &d).ok);
  }
  EXPECT_EQ(d.sample_time_ticks, s.sample_time_ticks);
  EXPECT_EQ(d.group_counter, s.group_counter);
  EXPECT_EQ(d.status, s.status);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(d.accel_mps2[i] - s.accel_mps2[i]), 0.5 * cfg.accel_lsb_mps2);
    EXPECT_LE(std::abs(d.gyro_radps[i] - s.gyro_radps[i]), 0.5 * cfg.gyro_lsb_radps);
  }
}

TEST(XsensCodec, WrongDlcIsAnErrorAndLeavesSampleUntouched) {
  const TimedFrame tf = MustParse("(1.000000) can0 034#0000FF0009");
  const XsensCanConfig cfg;
  XsensSample s;
  s.accel_mps2 = Vec3(1, 2, 3);
  const Status st = DecodeXsensFrame(tf.frame, XsensMessage::kAcceleration, cfg, &s);
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.reason.find("DLC 5, expected 6"), std::string::npos) << st.reason;
  EXPECT_EQ(s.accel_mps2, Vec3(1, 2, 3));
}

TEST(XsensCodec, ClassifyRespectsIdLengthAndFrameKind) {
  XsensCanConfig cfg;
  TimedFrame tf = MustParse("(1.000000) can0 00000034#0000FF0009CF");  // 29-bit 0x34
  EXPECT_EQ(ClassifyXsensFrame(tf.frame, cfg), XsensMessage::kUnknown);
  cfg.extended_id = true;
  EXPECT_EQ(ClassifyXsensFrame(tf.frame, cfg), XsensMessage::kAcceleration);
  tf = MustParse("(1.000000) can0 034#R");
  cfg.extended_id = false;
  EXPECT_EQ(ClassifyXsensFrame(tf.frame, cfg), XsensMessage::kUnknown);
}

TEST(XsensCodec, OptionalMessages) {
  XsensCanConfig cfg;
  cfg.delta_v_id = 0x031;
  cfg.delta_q_id = 0x033;
  cfg.free_acceleration_id = 0x035;
  cfg.temperature_id = 0x051;
  ASSERT_TRUE(cfg.Validate().ok) << cfg.Validate().reason;
  XsensSample s;
  s.delta_v_mps = Vec3(0.01, -0.02, 0.0245);
  s.delta_q_wxyz = Eigen::Vector4d(0.9999, 0.001, -0.002, 0.0005);
  s.free_accel_mps2 = Vec3(0.5, 0.25, -0.125);
  s.temperature_degc = 41.3;
  const auto frames = EncodeXsensSample(s, cfg);
  ASSERT_EQ(frames.size(), 9u);
  XsensSample d;
  for (const CanFrame& f : frames) {
    const XsensMessage m = ClassifyXsensFrame(f, cfg);
    ASSERT_NE(m, XsensMessage::kUnknown);
    ASSERT_TRUE(DecodeXsensFrame(f, m, cfg, &d).ok) << ToString(m);
  }
  ASSERT_TRUE(d.delta_v_mps && d.delta_q_wxyz && d.free_accel_mps2 && d.temperature_degc);
  EXPECT_NEAR(d.delta_v_mps->z(), 0.0245, 0.5 * cfg.delta_v_lsb_mps);
  EXPECT_NEAR((*d.delta_q_wxyz)[0], 0.9999, 0.5 * cfg.delta_q_lsb);
  EXPECT_EQ(*d.free_accel_mps2, Vec3(0.5, 0.25, -0.125));
  EXPECT_NEAR(*d.temperature_degc, 41.3, 0.5 * cfg.temperature_lsb_degc);
}

TEST(XsensCodec, ValidateRejectsBadConfigs) {
  XsensCanConfig cfg;
  EXPECT_TRUE(cfg.Validate().ok);
  cfg.rate_of_turn_id = cfg.acceleration_id;
  EXPECT_NE(cfg.Validate().reason.find("ids.rate_of_turn"), std::string::npos);
  cfg = XsensCanConfig{};
  cfg.acceleration_id = 0x800;
  EXPECT_NE(cfg.Validate().reason.find("11-bit"), std::string::npos);
  cfg.extended_id = true;
  EXPECT_TRUE(cfg.Validate().ok);
  cfg = XsensCanConfig{};
  cfg.accel_lsb_mps2 = 0.0;
  EXPECT_NE(cfg.Validate().reason.find("accel_lsb_mps2"), std::string::npos);
  cfg = XsensCanConfig{};
  cfg.sample_time_tick_s = 0.01;  // 10 ms tick at 400 Hz cannot time samples
  EXPECT_FALSE(cfg.Validate().ok);
  cfg = XsensCanConfig{};
  cfg.temperature_id = 0x005;
  EXPECT_NE(cfg.Validate().reason.find("ids.temperature"), std::string::npos);
}

}  // namespace
}  // namespace roamer::can
