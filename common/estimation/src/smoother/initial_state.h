#pragma once
// The one way the smoother starts: an InitialState, made by one of three constructors
// (standstill, in motion from radar, from a prior state), which the smoother turns into its first
// node, the initial priors (PriorTerms::Place) and the output's first covariance. Internal to
// roamer_estimation.
#include <optional>

#include "roamer/core/lie.h"
#include "roamer/estimation/estimator_state.h"
#include "roamer/estimation/initializer.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/estimation/smoother_params.h"

namespace roamer::estimation {

struct InitialState {
  enum class Origin { kStandstill, kInMotion, kPrior };
  Origin origin = Origin::kStandstill;
  int64_t stamp_ns = 0;              ///< the first node's time [ns]
  Pose3 T_world_imu;
  Vec3 v_world_mps = Vec3::Zero();
  Vec3 accel_bias_mps2 = Vec3::Zero();
  Vec3 gyro_bias_radps = Vec3::Zero();
  double gravity_mps2 = 9.80665;
  Mat6 pose_cov = Mat6::Identity();       ///< over [δθ; δp] (pose_manifold.h) [rad², m²]
  Mat3 vel_cov_world = Mat3::Identity();  ///< [m²/s²]
  Mat6 bias_cov = Mat6::Identity();       ///< over [b_a; b_g]
};

/// At rest: tilt and gyro bias from the rest segment, yaw and position 0, v = 0.
InitialState StartFromStandstill(const InitialEstimate& e, const SmootherParams& p);
/// In motion: tilt and body velocity from the radar fit, a new frame (position and yaw 0).
InitialState StartInMotion(const InMotionEstimate& e, const SmootherParams& p);
/// From a prior state (a restart): on the prior's stamp if the IMU buffer covers it, else on the
/// first buffered sample after it, extrapolated at constant velocity with the uncertainty grown
/// for the gap; its covariance inflated by restart_covariance_inflation and floored. nullopt while
/// the IMU buffer does not reach the prior's stamp yet.
std::optional<InitialState> StartFromPrior(const EstimatorState& prior, const SmootherImuBuffer& imu,
                                           const SmootherParams& p);

}  // namespace roamer::estimation
