#include "converter.h"

#include "roamer/service/service.h"

namespace roamer::lidar_bridge {

msg::LidarOdometry ToMsg(const LidarOdometryMeasurement& m, uint32_t seq) {
  msg::LidarOdometry out;
  service::FillHeader(out.header(), m.stamp_ns, seq, "imu");
  out.stamp_prev_ns(m.stamp_prev_ns);
  out.chain_id(m.chain_id);
  for (int i = 0; i < 3; ++i) out.p_prev_curr_m()[i] = m.T_prev_curr.p[i];
  const Quat q = m.T_prev_curr.q();
  out.q_prev_curr_xyzw() = {q.x(), q.y(), q.z(), q.w()};
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out.covariance()[6 * r + c] = m.covariance(r, c);
  out.quality(m.quality);
  return out;
}

lidar::Ros2OdometryInput FromRos2(const nav_msgs::msg::dds_::Odometry_& m) {
  lidar::Ros2OdometryInput in;
  in.stamp_sec = m.header().stamp().sec();
  in.stamp_nanosec = m.header().stamp().nanosec();
  in.frame_id = m.header().frame_id();
  in.child_frame_id = m.child_frame_id();
  const auto& pose = m.pose().pose();
  in.position = Vec3(pose.position().x(), pose.position().y(), pose.position().z());
  in.orientation_xyzw = {pose.orientation().x(), pose.orientation().y(), pose.orientation().z(),
                         pose.orientation().w()};
  for (size_t k = 0; k < 36; ++k) in.pose_covariance[k] = m.pose().covariance()[k];
  return in;
}

}  // namespace roamer::lidar_bridge
