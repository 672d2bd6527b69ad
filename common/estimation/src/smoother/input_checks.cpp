#include "input_checks.h"

#include <cmath>

#include "window.h"

namespace roamer::estimation {

bool AcceptImu(const ImuSample& s, int64_t last_imu_ns, int64_t imu_period_ns, SmootherCounters* c) {
  if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) {
    ++c->imu_dropped_invalid;
    return false;
  }
  if (last_imu_ns != kNoNode && s.stamp_ns <= last_imu_ns) {
    ++c->imu_dropped_out_of_order;
    return false;
  }
  // A clipped axis reads the range limit, not the motion: kept out of the preintegration (the
  // next good sample then spans the interval, as across any missing sample).
  if (ImuSampleClipped(s)) {
    ++c->imu_dropped_clipped;
    return false;
  }
  if (last_imu_ns != kNoNode && s.stamp_ns - last_imu_ns > 5 * imu_period_ns) ++c->imu_gaps;
  return true;
}

bool AcceptLidar(const LidarOdometryMeasurement& m, SmootherCounters* c) {
  if (!m.T_prev_curr.R.allFinite() || !m.T_prev_curr.p.allFinite() || !m.covariance.allFinite() ||
      m.stamp_ns <= m.stamp_prev_ns || m.covariance.diagonal().minCoeff() <= 0.0) {
    ++c->lidar_invalid;
    return false;
  }
  return true;
}

bool AcceptRadar(const RadarVelocityMeasurement& m, double max_abs_speed_mps, SmootherCounters* c) {
  if (!m.valid) {
    ++c->radar_not_valid;
    return false;
  }
  if (!std::isfinite(m.radial_speed_mps) || !std::isfinite(m.forward_speed_mps) ||
      !std::isfinite(m.azimuth_rad) || !std::isfinite(m.elevation_rad) ||
      std::abs(m.radial_speed_mps) > max_abs_speed_mps || std::abs(m.forward_speed_mps) > max_abs_speed_mps) {
    ++c->radar_invalid;
    return false;
  }
  return true;
}

bool AcceptPrior(const EstimatorState& prior) {
  return prior.T_world_imu.R.allFinite() && prior.T_world_imu.p.allFinite() &&
         prior.v_world_mps.allFinite() && prior.accel_bias_mps2.allFinite() &&
         prior.gyro_bias_radps.allFinite() && prior.pose_covariance_rot_pos.allFinite() &&
         prior.velocity_covariance_world.allFinite() && prior.gravity_mps2 > 5.0;
}

}  // namespace roamer::estimation
