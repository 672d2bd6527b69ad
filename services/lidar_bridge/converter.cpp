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

LidarOdometryMeasurement FromMsg(const msg::LidarOdometry& m) {
  LidarOdometryMeasurement out;
  out.stamp_ns = m.header().stamp_ns();
  out.seq = m.header().seq();
  out.stamp_prev_ns = m.stamp_prev_ns();
  out.chain_id = m.chain_id();
  const auto& q = m.q_prev_curr_xyzw();
  out.T_prev_curr =
      Pose3::FromQuat(Quat(q[3], q[0], q[1], q[2]),
                      Vec3(m.p_prev_curr_m()[0], m.p_prev_curr_m()[1], m.p_prev_curr_m()[2]));
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out.covariance(r, c) = m.covariance()[6 * r + c];
  out.quality = m.quality();
  return out;
}

}  // namespace roamer::lidar_bridge
