#include "roamer/estimation/smoother_factor_glue.h"

#include "roamer/estimation/radar_calibrated_velocity_factor.h"

#include "roamer/core/radar_geometry.h"
#include "roamer/estimation/lidar_relative_pose_factor.h"
#include "roamer/estimation/pose_prior_factor.h"
#include "roamer/estimation/radar_velocity_factors.h"
#include "roamer/estimation/velocity_bias_prior_factor.h"
#include "roamer/estimation/zero_velocity_factor.h"

namespace roamer::estimation {

std::unique_ptr<ceres::CostFunction> MakeLidarFactor(const Pose3& T_a_b, const Mat6& cov_rot_trans) {
  auto r = LidarRelativePoseFactor::Create(T_a_b, cov_rot_trans);
  if (!r) return nullptr;
  return std::move(*r);
}

std::unique_ptr<ceres::CostFunction> MakeZeroVelocityFactor(double sigma_mps) {
  return std::make_unique<ZeroVelocityFactor>(sigma_mps);
}

std::unique_ptr<ceres::CostFunction> MakeRadarFactor(RadarFactorType type,
                                                     const ImuPartialDelta& partial,
                                                     const Vec3& gyro_radps, const Pose3& T_imu_radar,
                                                     const RadarVelocityMeasurement& m,
                                                     double sigma_mps, double gravity_mps2) {
  RadarFactorContext ctx;
  ctx.T_imu_radar = T_imu_radar;
  ctx.gyro_radps = gyro_radps;
  ctx.partial = partial;
  ctx.gravity_mps2 = gravity_mps2;
  ctx.sigma_mps = sigma_mps;
  if (type == RadarFactorType::kForward) {
    return std::make_unique<RadarForwardVelocityFactor>(m.forward_speed_mps, ctx);
  }
  return std::make_unique<RadarRadialSpeedFactor>(
      m.radial_speed_mps, RadarBearing(m.azimuth_rad, m.elevation_rad), ctx);
}

std::unique_ptr<ceres::CostFunction> MakeRadarCalibratedFactor(RadarFactorType type,
                                                               const ImuPartialDelta& partial,
                                                               const Vec3& gyro_radps, const Vec3& accel_mps2,
                                                               const Vec3& gyro_mean_radps,
                                                               const Pose3& T_imu_radar,
                                                               const RadarVelocityMeasurement& m,
                                                               double sigma_mps, double gravity_mps2) {
  RadarFactorContext ctx;
  ctx.T_imu_radar = T_imu_radar;
  ctx.gyro_radps = gyro_radps;
  ctx.partial = partial;
  ctx.gravity_mps2 = gravity_mps2;
  ctx.sigma_mps = sigma_mps;
  if (type == RadarFactorType::kForward)
    return std::make_unique<RadarCalibratedVelocityFactor>(Vec3::UnitX(), m.forward_speed_mps, ctx, accel_mps2,
                                                           gyro_mean_radps);
  return std::make_unique<RadarCalibratedVelocityFactor>(-RadarBearing(m.azimuth_rad, m.elevation_rad),
                                                         m.radial_speed_mps, ctx, accel_mps2, gyro_mean_radps);
}

std::unique_ptr<ceres::CostFunction> MakePosePriorFactor(const Pose3& T_world_imu, const Mat6& cov_rot_pos) {
  auto r = PosePriorFactor::Create(T_world_imu, cov_rot_pos);
  if (!r) return nullptr;
  return std::move(*r);
}

std::unique_ptr<ceres::CostFunction> MakeTiltPriorFactor(const Mat3& R0, const Eigen::Matrix2d& cov_world_xy) {
  auto r = TiltPriorFactor::Create(R0, cov_world_xy);
  if (!r) return nullptr;
  return std::move(*r);
}

std::unique_ptr<ceres::CostFunction> MakeGaugeAnchorFactor(const Pose3& T_anchor) {
  // A gauge choice: nothing else constrains these directions, so the solution sits on the anchor
  // whatever σ; σ only sets the conditioning (comparable to the other factors' information).
  constexpr double kSigmaPositionM = 1e-3, kSigmaYawRad = 1e-4;
  return std::make_unique<GaugeAnchorFactor>(T_anchor, kSigmaPositionM, kSigmaYawRad);
}

std::unique_ptr<ceres::CostFunction> MakeVelocityBiasPriorFactor(const Vec3& v_world, const Vec3& ba,
                                                                 const Vec3& bg,
                                                                 const Eigen::Matrix<double, 9, 9>& cov) {
  auto r = VelocityBiasPriorFactor::Create(v_world, ba, bg, cov);
  if (!r) return nullptr;
  return std::move(*r);
}

}  // namespace roamer::estimation
