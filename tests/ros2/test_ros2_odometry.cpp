// nav_msgs/Odometry → LidarPoseSample (Ros2OdometryConverter) and on through the chain: frames,
// covariance order and frame, resets, and every bad message counted by its reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "roamer/lidar/chain.h"
#include "roamer/lidar/ros2_odometry.h"
#include "roamer/lidar/source_params.h"

namespace roamer::lidar {
namespace {

constexpr int64_t kT0 = 1'700'000'000'000'000'000LL;

Ros2OdometryInput Msg(int64_t t_ns, double x, const char* frame = "camera_init",
                      const char* child = "body") {
  Ros2OdometryInput m;
  m.stamp_sec = static_cast<int32_t>(t_ns / 1'000'000'000LL);
  m.stamp_nanosec = static_cast<uint32_t>(t_ns % 1'000'000'000LL);
  m.frame_id = frame;
  m.child_frame_id = child;
  m.position = Vec3(x, 0.0, 0.0);
  return m;
}

TEST(Ros2Odometry, CopiesStampPoseAndLocksTheChildFrame) {
  Ros2OdometryConverter c({});
  LidarPoseSample s;
  Ros2OdometryInput m = Msg(kT0 + 123, 1.5);
  m.orientation_xyzw = {0.0, 0.0, std::sin(0.25), std::cos(0.25)};
  ASSERT_EQ(c.Convert(m, &s), Ros2OdometryReject::kNone);
  EXPECT_EQ(s.stamp_ns, kT0 + 123);
  EXPECT_FALSE(s.has_seq);
  EXPECT_FALSE(s.has_covariance);  // all zero: not given
  EXPECT_FALSE(s.reset_flag);
  EXPECT_DOUBLE_EQ(s.p_odom_lidar_m.x(), 1.5);
  EXPECT_DOUBLE_EQ(s.q_odom_lidar.z(), std::sin(0.25));
  EXPECT_EQ(c.Convert(Msg(kT0 + 200, 1.6, "camera_init", "base_link"), &s),
            Ros2OdometryReject::kChildFrameMismatch);
  EXPECT_EQ(c.counters().rejected[static_cast<size_t>(Ros2OdometryReject::kChildFrameMismatch)], 1u);
  EXPECT_EQ(c.counters().without_covariance, 1u);
}

TEST(Ros2Odometry, ConfiguredFramesAreEnforced) {
  Ros2OdometryConverter c({"odom", "lidar"});
  LidarPoseSample s;
  EXPECT_EQ(c.Convert(Msg(kT0, 0.0, "map", "lidar"), &s), Ros2OdometryReject::kFrameMismatch);
  EXPECT_EQ(c.Convert(Msg(kT0, 0.0, "odom", "body"), &s), Ros2OdometryReject::kChildFrameMismatch);
  EXPECT_EQ(c.Convert(Msg(kT0, 0.0, "odom", "lidar"), &s), Ros2OdometryReject::kNone);
}

TEST(Ros2Odometry, BadStampsAndCovariancesAreRejected) {
  Ros2OdometryConverter c({});
  LidarPoseSample s;
  Ros2OdometryInput m = Msg(kT0, 0.0);
  m.stamp_nanosec = 1'000'000'000u;
  EXPECT_EQ(c.Convert(m, &s), Ros2OdometryReject::kBadStamp);
  m = Msg(kT0, 0.0);
  m.stamp_sec = -5;
  EXPECT_EQ(c.Convert(m, &s), Ros2OdometryReject::kBadStamp);
  m = Msg(kT0, 0.0);
  m.pose_covariance[1] = 0.1;  // (0, 1) without (1, 0)
  EXPECT_EQ(c.Convert(m, &s), Ros2OdometryReject::kBadCovariance);
  m = Msg(kT0, 0.0);
  m.pose_covariance[7] = -1.0;  // a negative variance
  EXPECT_EQ(c.Convert(m, &s), Ros2OdometryReject::kBadCovariance);
  m = Msg(kT0, 0.0);
  m.pose_covariance[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.Convert(m, &s), Ros2OdometryReject::kBadCovariance);
  EXPECT_EQ(c.counters().rejected[static_cast<size_t>(Ros2OdometryReject::kBadStamp)], 2u);
  EXPECT_EQ(c.counters().rejected[static_cast<size_t>(Ros2OdometryReject::kBadCovariance)], 3u);
}

TEST(Ros2Odometry, CovarianceIsReorderedAndRotatedIntoTheBodyFrame) {
  // Heading 90°: body x = odom y. ROS variances (x y z rx ry rz) = (1 2 3 4 5 6) in the odometry
  // frame are, in the body frame [rot; trans]: rot (5 4 6), trans (2 1 3).
  Ros2OdometryConverter c({});
  Ros2OdometryInput m = Msg(kT0, 0.0);
  m.orientation_xyzw = {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)};
  for (int i = 0; i < 6; ++i) m.pose_covariance[7 * i] = i + 1.0;
  LidarPoseSample s;
  ASSERT_EQ(c.Convert(m, &s), Ros2OdometryReject::kNone);
  ASSERT_TRUE(s.has_covariance);
  Vec6 want;
  want << 5, 4, 6, 2, 1, 3;
  EXPECT_LT((s.covariance_lidar.diagonal() - want).norm(), 1e-12) << s.covariance_lidar.diagonal().transpose();
}

TEST(Ros2Odometry, ThroughTheChainEveryBadMessageIsCountedByReason) {
  LidarChainParams cp;
  cp.T_imu_lidar = Pose3::Identity();
  LidarOdometryChain chain(cp);
  Ros2OdometryConverter conv({});
  auto push = [&](const Ros2OdometryInput& m) {
    LidarPoseSample s;
    if (conv.Convert(m, &s) != Ros2OdometryReject::kNone) return ChainStep{};
    return chain.Push(s);
  };
  const int64_t dt = 100'000'000;  // 10 Hz
  EXPECT_EQ(push(Msg(kT0, 0.0)).chain_started, ChainStartReason::kFirstPose);
  EXPECT_TRUE(push(Msg(kT0 + dt, 0.5)).factor.has_value());
  Ros2OdometryInput nan = Msg(kT0 + 2 * dt, 1.0);
  nan.position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(push(nan).rejected, PoseRejectReason::kNonFinite);
  Ros2OdometryInput skew = Msg(kT0 + 2 * dt, 1.0);
  skew.orientation_xyzw = {0.0, 0.0, 0.0, 1.1};
  EXPECT_EQ(push(skew).rejected, PoseRejectReason::kNonUnitQuaternion);
  EXPECT_EQ(push(Msg(kT0 + dt, 0.5)).rejected, PoseRejectReason::kDuplicate);
  EXPECT_EQ(push(Msg(kT0 + dt / 2, 0.3)).rejected, PoseRejectReason::kOutOfOrder);
  const ChainStep ok = push(Msg(kT0 + 2 * dt, 1.0));
  ASSERT_TRUE(ok.factor.has_value());
  EXPECT_NEAR(ok.factor->T_prev_curr.p.x(), 0.5, 1e-12);
  // A new odometry origin (the upstream restarted with another frame): a new chain, no factor.
  const ChainStep reset = push(Msg(kT0 + 3 * dt, 0.0, "camera_init_2"));
  EXPECT_EQ(reset.chain_started, ChainStartReason::kUpstreamFlag);
  EXPECT_FALSE(reset.factor.has_value());
  EXPECT_EQ(conv.counters().frame_changes, 1u);
  // A jump with the same frame: the chain's origin-jump test.
  EXPECT_EQ(push(Msg(kT0 + 4 * dt, 80.0, "camera_init_2")).chain_started, ChainStartReason::kOriginJump);
  const ChainCounters& cc = chain.counters();
  EXPECT_EQ(cc.rejected[static_cast<size_t>(PoseRejectReason::kNonFinite)], 1u);
  EXPECT_EQ(cc.rejected[static_cast<size_t>(PoseRejectReason::kNonUnitQuaternion)], 1u);
  EXPECT_EQ(cc.rejected[static_cast<size_t>(PoseRejectReason::kDuplicate)], 1u);
  EXPECT_EQ(cc.rejected[static_cast<size_t>(PoseRejectReason::kOutOfOrder)], 1u);
  EXPECT_EQ(cc.factors, 2u);
  EXPECT_EQ(cc.resets(), 2u);
}

TEST(Ros2Odometry, SourceParamsRefuseRelativeTopicsAndUnknownExtrinsics) {
  LidarRos2SourceParams p;
  EXPECT_TRUE(p.Validate());
  p.topic = "Odometry";
  EXPECT_FALSE(p.Validate());
  p.topic = "/Odometry";
  p.child_frame_to_imu = "lidar";
  EXPECT_FALSE(p.Validate());
  p.child_frame_to_imu = "identity";
  p.queue_depth = 0;
  EXPECT_FALSE(p.Validate());
}

}  // namespace
}  // namespace roamer::lidar
