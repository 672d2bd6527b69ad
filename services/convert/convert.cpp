#include "roamer/convert/convert.h"

#include <cmath>

namespace roamer::convert {

ImuSample FromMsg(const msg::Imu& m) {
  ImuSample s;
  s.stamp_ns = m.header().stamp_ns();
  s.seq = m.header().seq();
  for (int k = 0; k < 3; ++k) {
    s.accel_mps2[k] = m.accel_mps2()[k];
    s.gyro_radps[k] = m.gyro_radps()[k];
  }
  s.status = m.status();
  return s;
}

bool FromMsg(const msg::LidarOdometry& m, LidarOdometryMeasurement* out) {
  const auto& q = m.q_prev_curr_xyzw();
  const Quat quat(q[3], q[0], q[1], q[2]);
  if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > kQuatUnitTol) return false;
  out->stamp_prev_ns = m.stamp_prev_ns();
  out->stamp_ns = m.header().stamp_ns();
  out->seq = m.header().seq();
  out->chain_id = m.chain_id();
  out->T_prev_curr = Pose3::FromQuat(quat, Vec3(m.p_prev_curr_m()[0], m.p_prev_curr_m()[1], m.p_prev_curr_m()[2]));
  for (int k = 0; k < 36; ++k) out->covariance(k / 6, k % 6) = m.covariance()[k];
  out->quality = m.quality();
  return true;
}

RadarVelocityMeasurement FromMsg(const msg::RadarVelocity& m) {
  RadarVelocityMeasurement r;
  r.stamp_ns = m.header().stamp_ns();
  r.seq = m.header().seq();
  r.azimuth_rad = m.azimuth_rad();
  r.elevation_rad = m.elevation_rad();
  r.radial_speed_mps = m.radial_speed_mps();
  r.forward_speed_mps = m.forward_speed_mps();
  r.doppler_bin = m.doppler_bin();
  r.votes = m.votes();
  r.pixels_with_detections = m.pixels_with_detections();
  r.valid = m.valid();
  r.reason = m.reject_reason() <= static_cast<uint8_t>(RadarRejectReason::kNoDetections)
                 ? static_cast<RadarRejectReason>(m.reject_reason())
                 : RadarRejectReason::kMalformed;
  return r;
}

}  // namespace roamer::convert
