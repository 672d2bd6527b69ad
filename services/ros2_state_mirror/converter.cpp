#include "converter.h"

#include <cmath>

#include "roamer/core/ros_conventions.h"

namespace roamer::ros2_mirror {

namespace {

bool Usable(const msg::State& s) {
  for (double v : s.p_world_imu_m()) if (!std::isfinite(v)) return false;
  for (double v : s.v_body_mps()) if (!std::isfinite(v)) return false;
  for (double v : s.omega_body_radps()) if (!std::isfinite(v)) return false;
  for (double v : s.pose_covariance()) if (!std::isfinite(v)) return false;
  for (double v : s.velocity_covariance()) if (!std::isfinite(v)) return false;
  const auto& q = s.q_world_imu_xyzw();
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::isfinite(n) && std::abs(n - 1.0) < 1e-3;
}

template <typename RosHeader>
bool FillRosHeader(int64_t stamp_ns, const std::string& frame, RosHeader* h) {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  if (!NsToRosTime(stamp_ns, &sec, &nanosec)) return false;
  h->stamp().sec(sec);
  h->stamp().nanosec(nanosec);
  h->frame_id(frame);
  return true;
}

}  // namespace

bool ToOdometry(const msg::State& s, const Frames& f, double omega_variance_radps2,
                nav_msgs::msg::dds_::Odometry_* out) {
  if (!Usable(s) || !FillRosHeader(s.header().stamp_ns(), f.world, &out->header())) return false;
  out->child_frame_id(f.body);
  const auto& q = s.q_world_imu_xyzw();
  auto& pose = out->pose().pose();
  pose.position().x(s.p_world_imu_m()[0]);
  pose.position().y(s.p_world_imu_m()[1]);
  pose.position().z(s.p_world_imu_m()[2]);
  pose.orientation().x(q[0]);
  pose.orientation().y(q[1]);
  pose.orientation().z(q[2]);
  pose.orientation().w(q[3]);
  auto& twist = out->twist().twist();
  twist.linear().x(s.v_body_mps()[0]);
  twist.linear().y(s.v_body_mps()[1]);
  twist.linear().z(s.v_body_mps()[2]);
  twist.angular().x(s.omega_body_radps()[0]);
  twist.angular().y(s.omega_body_radps()[1]);
  twist.angular().z(s.omega_body_radps()[2]);

  const Mat3 R = Quat(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  Mat6 pose_cov;
  for (int k = 0; k < 36; ++k) pose_cov(k / 6, k % 6) = s.pose_covariance()[k];
  Mat3 vel_cov;
  for (int k = 0; k < 9; ++k) vel_cov(k / 3, k % 3) = s.velocity_covariance()[k];
  const Vec3 v_body(s.v_body_mps()[0], s.v_body_mps()[1], s.v_body_mps()[2]);
  const Mat6 ros_pose = PoseCovarianceToRos(pose_cov, R);
  const Mat6 ros_twist =
      TwistCovarianceToRos(vel_cov, pose_cov.block<3, 3>(0, 0), v_body, R, omega_variance_radps2);
  for (int k = 0; k < 36; ++k) {
    out->pose().covariance()[k] = ros_pose(k / 6, k % 6);
    out->twist().covariance()[k] = ros_twist(k / 6, k % 6);
  }
  return true;
}

bool ToTf(const msg::State& s, const Frames& f, tf2_msgs::msg::dds_::TFMessage_* out) {
  geometry_msgs::msg::dds_::TransformStamped_ t;
  if (!Usable(s) || !FillRosHeader(s.header().stamp_ns(), f.world, &t.header())) return false;
  t.child_frame_id(f.body);
  const auto& q = s.q_world_imu_xyzw();
  t.transform().translation().x(s.p_world_imu_m()[0]);
  t.transform().translation().y(s.p_world_imu_m()[1]);
  t.transform().translation().z(s.p_world_imu_m()[2]);
  t.transform().rotation().x(q[0]);
  t.transform().rotation().y(q[1]);
  t.transform().rotation().z(q[2]);
  t.transform().rotation().w(q[3]);
  out->transforms().clear();
  out->transforms().push_back(t);
  return true;
}

}  // namespace roamer::ros2_mirror
