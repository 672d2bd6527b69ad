#include "converter.h"

#include <cmath>

#include "roamer/service/service.h"

namespace roamer::fusion {

bool FromMsg(const msg::State& m, formats::PriorStateEvent* out) {
  const auto& q = m.q_world_imu_xyzw();
  const Quat quat(q[3], q[0], q[1], q[2]);
  if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > 1e-3) return false;
  out->stamp_ns = m.header().stamp_ns();
  out->T_world_imu = Pose3::FromQuat(quat, Vec3(m.p_world_imu_m()[0], m.p_world_imu_m()[1], m.p_world_imu_m()[2]));
  for (int k = 0; k < 3; ++k) {
    out->v_world_mps[k] = m.v_world_mps()[k];
    out->accel_bias_mps2[k] = m.accel_bias_mps2()[k];
    out->gyro_bias_radps[k] = m.gyro_bias_radps()[k];
  }
  for (int k = 0; k < 36; ++k) out->pose_covariance_rot_pos(k / 6, k % 6) = m.pose_covariance()[k];
  for (int k = 0; k < 9; ++k) out->velocity_covariance_world(k / 3, k % 3) = m.velocity_covariance()[k];
  const bool finite = out->T_world_imu.p.allFinite() && out->v_world_mps.allFinite() &&
                      out->accel_bias_mps2.allFinite() && out->gyro_bias_radps.allFinite() &&
                      out->pose_covariance_rot_pos.allFinite() && out->velocity_covariance_world.allFinite();
  return finite;
}

void ToMsg(const estimation::EstimatorState& s, uint32_t seq, msg::State* m) {
  service::FillHeader(m->header(), s.stamp_ns, seq, "world");
  const Quat q = s.T_world_imu.q();
  const Vec3 v_body = s.v_imu_mps();
  for (int k = 0; k < 3; ++k) {
    m->p_world_imu_m()[k] = s.T_world_imu.p[k];
    m->v_world_mps()[k] = s.v_world_mps[k];
    m->v_body_mps()[k] = v_body[k];
    m->omega_body_radps()[k] = s.omega_imu_radps[k];
    m->accel_bias_mps2()[k] = s.accel_bias_mps2[k];
    m->gyro_bias_radps()[k] = s.gyro_bias_radps[k];
  }
  m->q_world_imu_xyzw({q.x(), q.y(), q.z(), q.w()});
  for (int k = 0; k < 36; ++k) m->pose_covariance()[k] = s.pose_covariance_rot_pos(k / 6, k % 6);
  for (int k = 0; k < 9; ++k) m->velocity_covariance()[k] = s.velocity_covariance_world(k / 3, k % 3);
  m->mode(static_cast<uint8_t>(s.mode));
  m->flags(s.flags);
}

}  // namespace roamer::fusion
