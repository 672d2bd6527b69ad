#include "roamer/estimation/prior_event.h"

namespace roamer::estimation {

EstimatorState FromPriorEvent(const formats::PriorStateEvent& p) {
  EstimatorState s;
  s.stamp_ns = p.stamp_ns;
  s.T_world_imu = p.T_world_imu;
  s.v_world_mps = p.v_world_mps;
  s.accel_bias_mps2 = p.accel_bias_mps2;
  s.gyro_bias_radps = p.gyro_bias_radps;
  s.gravity_mps2 = p.gravity_mps2;
  s.pose_covariance_rot_pos = p.pose_covariance_rot_pos;
  s.velocity_covariance_world = p.velocity_covariance_world;
  return s;
}

formats::PriorStateEvent ToPriorEvent(const EstimatorState& s) {
  formats::PriorStateEvent p;
  p.stamp_ns = s.stamp_ns;
  p.T_world_imu = s.T_world_imu;
  p.v_world_mps = s.v_world_mps;
  p.accel_bias_mps2 = s.accel_bias_mps2;
  p.gyro_bias_radps = s.gyro_bias_radps;
  p.gravity_mps2 = s.gravity_mps2;
  p.pose_covariance_rot_pos = s.pose_covariance_rot_pos;
  p.velocity_covariance_world = s.velocity_covariance_world;
  return p;
}

}  // namespace roamer::estimation
