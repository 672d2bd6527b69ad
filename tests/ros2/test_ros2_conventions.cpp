// ROS 2 conventions: covariance mapping (ours → nav_msgs/Odometry), ROS time, ROS topic names.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "roamer/core/lie.h"
#include "roamer/core/ros_conventions.h"
#include "roamer/transport/topics.h"

namespace roamer {
namespace {

Mat3 Yaw(double rad) { return FromRollPitchYaw(0.0, 0.0, rad); }

TEST(Ros2Covariance, IdentityAttitudeOnlyReordersRotationAndPosition) {
  Mat6 ours = Mat6::Zero();
  ours.diagonal() << 1, 2, 3, 4, 5, 6;  // [rot x y z; pos x y z]
  ours(0, 3) = ours(3, 0) = 0.5;        // rot x with pos x
  const Mat6 ros = PoseCovarianceToRos(ours, Mat3::Identity());
  Vec6 want;
  want << 4, 5, 6, 1, 2, 3;  // [x y z; rx ry rz]
  EXPECT_TRUE(ros.diagonal().isApprox(want));
  EXPECT_DOUBLE_EQ(ros(3, 0), 0.5);  // rot x (row 3) with x (column 0)
  EXPECT_DOUBLE_EQ(ros(0, 3), 0.5);
}

TEST(Ros2Covariance, BodyRotationUncertaintyIsExpressedInTheWorldFrame) {
  // Heading 90° (body x = world y): an uncertainty about the body's x axis is one about world y;
  // the world-frame position block is untouched.
  Mat6 ours = Mat6::Zero();
  ours.diagonal() << 0.01, 0.0, 0.0, 1.0, 2.0, 3.0;
  const Mat6 ros = PoseCovarianceToRos(ours, Yaw(M_PI / 2));
  EXPECT_NEAR(ros(3, 3), 0.0, 1e-15);
  EXPECT_NEAR(ros(4, 4), 0.01, 1e-15);
  EXPECT_NEAR(ros(5, 5), 0.0, 1e-15);
  EXPECT_NEAR(ros(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(ros(1, 1), 2.0, 1e-15);
}

TEST(Ros2Covariance, MappingMatchesPerturbationsThroughTheRealRotation) {
  // A small perturbation of ours, R·Exp(δθ), p + δp, seen as ROS's world-frame error
  // (δp, Log(R' Rᵀ)) must be J δ for the J the mapping uses: check column by column.
  const Mat3 R = FromRollPitchYaw(0.3, -0.2, 1.1);
  for (int k = 0; k < 6; ++k) {
    Vec6 d = Vec6::Zero();
    d[k] = 1e-6;  // ours: [δθ body; δp world]
    const Mat3 R2 = R * ExpSO3(d.head<3>());
    Vec6 ros_err;
    ros_err << d.tail<3>(), LogSO3(R2 * R.transpose());
    Mat6 ours = Mat6::Zero();
    ours(k, k) = 1.0;
    const Mat6 ros = PoseCovarianceToRos(ours, R);
    // Σ_ros = J e_k e_kᵀ Jᵀ: its diagonal is the squared k-th column of J.
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(ros(i, i), std::pow(ros_err[i] / 1e-6, 2), 1e-6) << k << " " << i;
  }
}

TEST(Ros2Covariance, BodyVelocityGetsTheWorldVelocityAndTheHeadingUncertainty) {
  const Mat3 R = Yaw(M_PI / 2);
  Mat3 vel_world = Vec3(1.0, 2.0, 3.0).asDiagonal();
  Mat3 rot = Vec3(0.0, 0.0, 1e-4).asDiagonal();  // yaw only
  const Mat6 ros = TwistCovarianceToRos(vel_world, rot, Vec3(10.0, 0.0, 0.0), R, 2.5e-5);
  EXPECT_NEAR(ros(0, 0), 2.0, 1e-12);          // body x = world y
  EXPECT_NEAR(ros(1, 1), 1.0 + 0.01, 1e-12);   // world x, plus v² σ_yaw² sideways
  EXPECT_NEAR(ros(2, 2), 3.0, 1e-12);
  for (int i = 3; i < 6; ++i) EXPECT_DOUBLE_EQ(ros(i, i), 2.5e-5);
  EXPECT_DOUBLE_EQ(ros(0, 3), 0.0);
}

TEST(Ros2Time, SplitsIntoSecondsAndNanosecondsBelowOneSecond) {
  int32_t s = 0;
  uint32_t ns = 0;
  ASSERT_TRUE(NsToRosTime(1'700'000'000'123'456'789LL, &s, &ns));
  EXPECT_EQ(s, 1'700'000'000);
  EXPECT_EQ(ns, 123'456'789u);
  ASSERT_TRUE(NsToRosTime(-1, &s, &ns));
  EXPECT_EQ(s, -1);
  EXPECT_EQ(ns, 999'999'999u);
  EXPECT_EQ(RosTimeToNs(s, ns), -1);
  EXPECT_FALSE(NsToRosTime(int64_t{1} << 62, &s, &ns));  // beyond int32 seconds (year 2038+)
}

TEST(Ros2Topic, AbsoluteNamesMapToRtTopics) {
  EXPECT_EQ(*transport::Ros2DdsTopic("/Odometry"), "rt/Odometry");
  EXPECT_EQ(*transport::Ros2DdsTopic("/roamer/odometry"), "rt/roamer/odometry");
  EXPECT_EQ(*transport::Ros2DdsTopic("/tf"), "rt/tf");
  for (const char* bad : {"", "Odometry", "~/odom", "/a//b", "/a/", "/", "/1a", "/a b", "/a-b"}) {
    auto r = transport::Ros2DdsTopic(bad);
    EXPECT_FALSE(r) << bad;
    EXPECT_FALSE(r.reason.empty());
  }
}

}  // namespace
}  // namespace roamer
