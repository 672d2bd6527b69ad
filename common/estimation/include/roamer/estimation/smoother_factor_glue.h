#pragma once
// The smoother's one seam to the factor library (E1's factors and marginalisation): every factor
// the smoother creates is made here, so the window logic in smoother.cpp reads as graph
// bookkeeping and a change of a factor's constructor touches one file.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include <Eigen/Core>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "roamer/core/measurements.h"
#include "roamer/estimation/imu_preintegration.h"
#include "roamer/estimation/smoother_params.h"

namespace roamer::estimation {

class MarginalizationInfo;

// Factories return nullptr when the factor library rejects the input (e.g. a covariance that is
// not symmetric positive definite); the smoother counts and skips such a measurement.

/// Relative pose T_{a b} between two pose blocks, covariance over [rot; trans].
std::unique_ptr<ceres::CostFunction> MakeLidarFactor(const Pose3& T_a_b, const Mat6& cov_rot_trans);
/// v_world = 0 on a velocity block.
std::unique_ptr<ceres::CostFunction> MakeZeroVelocityFactor(double sigma_mps);
/// Radar factor on (pose_i, vel_i, bias_i) of the node preceding the beam.
std::unique_ptr<ceres::CostFunction> MakeRadarFactor(RadarFactorType type,
                                                     const ImuPartialDelta& partial,
                                                     const Vec3& gyro_radps, const Pose3& T_imu_radar,
                                                     const RadarVelocityMeasurement& m,
                                                     double sigma_mps, double gravity_mps2);
/// Radar factor with the calibration blocks (radar_calibrated_velocity_factor.h) on
/// (pose_i, vel_i, bias_i, δt_radar, δφ_radar); gyro_radps the gyro when the beam was taken (lever arm),
/// accel_mps2 and gyro_mean_radps those of the time-offset term (the factor's constructor).
std::unique_ptr<ceres::CostFunction> MakeRadarCalibratedFactor(RadarFactorType type,
                                                               const ImuPartialDelta& partial,
                                                               const Vec3& gyro_radps, const Vec3& accel_mps2,
                                                               const Vec3& gyro_mean_radps,
                                                               const Pose3& T_imu_radar,
                                                               const RadarVelocityMeasurement& m,
                                                               double sigma_mps, double gravity_mps2);
/// Priors; pose covariance over the PoseManifold tangent [δθ; δp].
std::unique_ptr<ceres::CostFunction> MakePosePriorFactor(const Pose3& T_world_imu, const Mat6& cov_rot_pos);
/// Joint prior on (velocity, bias) blocks; covariance over [v (world); b_a; b_g].
std::unique_ptr<ceres::CostFunction> MakeVelocityBiasPriorFactor(const Vec3& v_world, const Vec3& ba,
                                                                 const Vec3& bg,
                                                                 const Eigen::Matrix<double, 9, 9>& cov);

/// Roll and pitch of a pose block near R0 (world-frame tilt covariance), no gauge information.
std::unique_ptr<ceres::CostFunction> MakeTiltPriorFactor(const Mat3& R0, const Eigen::Matrix2d& cov_world_xy);
/// Position and yaw of a pose block held at T_anchor (gauge fixing, see pose_prior_factor.h).
std::unique_ptr<ceres::CostFunction> MakeGaugeAnchorFactor(const Pose3& T_anchor);

/// The marginalisation prior of the window: collects the terms touching the states that leave,
/// forms the Schur-complement prior (MarginalizationInfo) and keeps only the resulting
/// MarginalizationFactor and its blocks. Terms are borrowed: the smoother keeps owning its cost
/// functions (they are wrapped in non-owning adapters, since MarginalizationInfo takes ownership
/// of what it is given); losses are fresh Huber copies.
class MarginalizationPrior {
 public:
  MarginalizationPrior();
  ~MarginalizationPrior();
  /// Adds the previous prior as a term of this marginalisation.
  void AddPrevious(const MarginalizationPrior& previous, const std::set<const double*>& drop);
  /// Adds one term (borrowed cost, Huber scale or ≤ 0 for none, its parameter blocks); blocks in
  /// `drop` are marginalised.
  void AddTerm(const ceres::CostFunction* cost, double huber_scale,
               const std::vector<double*>& blocks, const std::set<const double*>& drop);
  /// A random walk of a Euclidean block over the time the window moves on (variance per axis
  /// [units²]), applied to the prior by Marginalise() (MarginalizationInfo::AddRandomWalk); a
  /// block the prior does not reach has no information to diffuse and is skipped.
  void AddRandomWalk(const double* block, Eigen::VectorXd variance);
  /// Linearises all terms at the current block values and forms the prior (then the random
  /// walks); false (with the reason in last_error()) if the factor library refuses.
  bool Marginalise();
  /// Whether the prior constrains this block.
  bool Involves(const double* block) const;
  ceres::CostFunction* factor() const { return factor_.get(); }
  const std::vector<double*>& blocks() const { return blocks_; }
  const std::string& last_error() const { return error_; }

 private:
  std::unique_ptr<MarginalizationInfo> info_;
  std::vector<std::pair<const double*, Eigen::VectorXd>> random_walks_;
  std::unique_ptr<ceres::CostFunction> factor_;
  std::vector<double*> blocks_;
  std::string error_;
};

}  // namespace roamer::estimation
