#pragma once
// Our state's uncertainty in ROS 2's conventions (nav_msgs/Odometry), for the ROS 2 mirror.
//
// Ours (roamer/estimation/estimator_state.h, idl/State.idl): pose covariance over
// [δθ (body frame, R·Exp(δθ)); δp (world frame, p + δp)], velocity covariance over δv_world.
// ROS (nav_msgs/Odometry): pose covariance over (x, y, z, rot x, rot y, rot z) of the pose in
// header.frame_id (our world), i.e. [δp_world; δθ_world]; twist covariance over
// (vx, vy, vz, wx, wy, wz) in child_frame_id (our IMU frame).
//
// Pose. R·Exp(δθ) = Exp(R δθ)·R, so δθ_world = R δθ_body; with J = [[0, I], [R, 0]] (rows: ROS
// order, columns: ours), Σ_ros = J Σ Jᵀ. The cross blocks move with it.
//
// Linear velocity in the body frame: v_b = Rᵀ v_w. Perturbing R·Exp(δθ) and v_w + δv,
//   v_b' = Exp(−δθ) Rᵀ (v_w + δv) ≈ v_b + [v_b]× δθ + Rᵀ δv,
// so Σ_vb = Rᵀ Σ_vv R + [v_b]× Σ_θθ [v_b]×ᵀ, to first order and taking δv and δθ as
// uncorrelated (the State carries no velocity–attitude cross-covariance).
//
// Angular velocity: the State's omega is the bias-corrected gyro sample; its per-sample variance
// is the gyro white noise, σ² = N_g² · f_s (noise density N_g [rad/s/√Hz], rate f_s), given by
// the caller (from vehicle.yaml). Linear–angular cross blocks are 0.
#include <cstdint>

#include "roamer/core/lie.h"

namespace roamer {

/// ROS (x y z rx ry rz, world) pose covariance from ours ([δθ body; δp world]).
Mat6 PoseCovarianceToRos(const Mat6& cov_rot_pos, const Mat3& R_world_imu);
/// ROS (vx vy vz wx wy wz, body) twist covariance from the world velocity covariance, the
/// attitude block of our pose covariance and the per-axis angular rate variance [rad²/s²].
Mat6 TwistCovarianceToRos(const Mat3& vel_cov_world, const Mat3& rot_cov_body,
                          const Vec3& v_body_mps, const Mat3& R_world_imu,
                          double omega_variance_radps2);

/// builtin_interfaces/Time from ns since the epoch: sec = floor(t / 1e9), 0 ≤ nanosec < 1e9.
/// False if the time does not fit ROS 2's int32 seconds.
[[nodiscard]] bool NsToRosTime(int64_t t_ns, int32_t* sec, uint32_t* nanosec);
/// ns since the epoch from a builtin_interfaces/Time (nanosec must be < 1e9).
int64_t RosTimeToNs(int32_t sec, uint32_t nanosec);

}  // namespace roamer
