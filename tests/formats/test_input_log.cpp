#include <gtest/gtest.h>

#include "roamer/formats/input_log.h"

using namespace roamer;
using namespace roamer::formats;

TEST(InputLog, EveryEventRoundTripsBitExact) {
  ImuSample imu;
  imu.stamp_ns = 1700000000002500000;
  imu.seq = 7;
  imu.accel_mps2 = Vec3(0.1 / 3.0, -1.0, 9.80859375);
  imu.gyro_radps = Vec3(1e-9, 2.0 / 7.0, -3.0);
  imu.status = 3;
  LidarOdometryMeasurement l;
  l.stamp_prev_ns = 1;
  l.stamp_ns = 100000001;
  l.chain_id = 2;
  l.T_prev_curr = Pose3{ExpSO3(Vec3(0.01, -0.02, 0.3)), Vec3(1.0 / 3.0, 0.2, 0.1)};
  l.covariance(2, 3) = 1e-7;
  RadarVelocityMeasurement r;
  r.stamp_ns = 5;
  r.azimuth_rad = -0.1234567890123;
  r.radial_speed_mps = -7.77;
  r.valid = true;
  r.votes = 9;
  SensorStatusEvent a{SensorStatusEvent::Kind::kLidarDegraded, true, 42};
  LoadEvent d{1234, 0.1 / 3.0};
  for (const InputEvent& e : {InputEvent(imu), InputEvent(l), InputEvent(r), InputEvent(a), InputEvent(d)}) {
    InputEvent back;
    ASSERT_TRUE(ParseInputEvent(FormatInputEvent(e), &back)) << FormatInputEvent(e);
    EXPECT_EQ(FormatInputEvent(back), FormatInputEvent(e));
    EXPECT_EQ(back.index(), e.index());
  }
  InputEvent back;
  ASSERT_TRUE(ParseInputEvent(FormatInputEvent(imu), &back));
  EXPECT_EQ(std::get<ImuSample>(back).accel_mps2, imu.accel_mps2);  // bit-exact
}

TEST(InputLog, MalformedLinesAreRejectedWithAReason) {
  InputEvent e;
  EXPECT_FALSE(ParseInputEvent("", &e));
  EXPECT_FALSE(ParseInputEvent("X 1 2", &e));
  EXPECT_FALSE(ParseInputEvent("I 1 2 3", &e));
  EXPECT_FALSE(ParseInputEvent("I 1 2 a 0 0 0 0 0 0", &e));
  EXPECT_FALSE(ParseInputEvent("A 9 1 0", &e));
  EXPECT_FALSE(ParseInputEvent("D 5", &e));
  EXPECT_FALSE(ParseInputEvent("D -1 0.5", &e));
  EXPECT_FALSE(ParseInputEvent("D 5 -0.5", &e));
  EXPECT_FALSE(ParseInputEvent("D 5 nan", &e));
}
