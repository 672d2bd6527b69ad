#pragma once
// LiDAR relative-pose factor with the LiDAR odometry's time offset δt as a parameter block.
//
// Blocks: pose_a[7], vel_a[3], pose_b[7], vel_b[3] of the nodes at the two scan stamps t_a, t_b,
// td[1] (roamer/sim/calibration_error.h convention: a pose stamped t was registered at t − δt).
// Each node's pose is carried back to its scan's true instant τ_k = t_k − δt with the IMU over
// [t_k − s, t_k], s = δt̂ the current estimate (LidarEndCarry: the preintegration over that short
// interval at the node's bias, Forster eq. 33–35 solved for the earlier state), and linearised in
// δt around s with the body rate ω_k and the velocity at t_k − s:
//   R_τ = R_k A_k,   v_τ = v_k + c_v + R_k b_v,   ε = δt − s,
//   T_k' = {R_k A_k Exp(−ω_k ε),  p_k − δt v_k + (c_p − ε c_v) + R_k (b_p − ε b_v)}
// (p_k − s v_k + c_p + R_k b_p is the position at t_k − s; −ε v_τ carries it on). At δt = s the
// carry is the IMU's own motion over [t_k − δt, t_k], both ends at their own rate and
// acceleration: a first-order carry with one rate for both ends (the increment's mean) and the
// node velocities leaves, on rough terrain, each end's δt·(ω_k − ω̄) (several 0.1 rad/s of pitch
// rate in bumps: ~10 mrad at 40 ms) and ½ a δt² of the bumps' vertical acceleration in the
// increment. With s = 0 (A = I, b = c = 0) it is that first-order carry with the rate ω_k.
// Then the residual of lidar_relative_pose_factor.h on (T_a', T_b'):
//   E = T_m⁻¹ T_a'⁻¹ T_b',  r = Log(E) [rot; trans],  residual = S r.
// Jacobians: with G_a = −J_r⁻¹(r) Ad(T_b'⁻¹ T_a') M(R_a'), G_b = J_r⁻¹(r) M(R_b') the derivatives
// of r w.r.t. the tangent [δθ'; δp'] of T_a', T_b' (PoseTangentToSe3: blockdiag(I, Rᵀ)), and
//   δθ' = Exp(ω ε) Aᵀ δθ − ω dε      (R Exp(δθ) A Exp(−ωε) = R' Exp(Exp(ωε) Aᵀ δθ)),
//   δp' = δp − δt δv − R [b_p − ε b_v]× δθ − v_τ dε,
// so ∂r/∂δθ_k = G_k[:, θ] Exp(ω ε) Aᵀ − G_k[:, p] R_k [b_p − ε b_v]×, ∂r/∂δp_k = G_k[:, p],
//    ∂r/∂v_k = −δt G_k[:, p],  ∂r/∂δt = Σ_k (−G_k[:, θ] ω_k − G_k[:, p] v_τ,k).
// The carry is held fixed in a solve (the smoother rebuilds it when δt̂ moves by more than 1 ms
// or a node's bias moves: lidar_terms.cpp), so the linearisation in ε stays within ~1 ms.
// Pose tangent columns: each pose block's Jacobian is 6×7 in the pose_manifold.h [tangent; 0]
// convention with the tangent [δθ (columns 0–2); δp (columns 3–5)].
// With s = 0 carries, at δt = 0 the residual and the pose Jacobians are LidarRelativePoseFactor's.
#include <ceres/sized_cost_function.h>

#include <memory>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::estimation {

/// The IMU's motion from one end's node (time t_k) back to t_k − s: an affine map of the node's
/// state, R_τ = R_k A, v_τ = v_k + c_v + R_k b_v, p_τ = p_k − s v_k + c_p + R_k b_p, and the
/// body rate at t_k − s.
struct LidarEndCarry {
  double td_lin_s = 0.0;                  ///< s, the offset the carry spans [s]
  Mat3 R_shift = Mat3::Identity();        ///< A = R_kᵀ R_τ
  Vec3 v_body_mps = Vec3::Zero();         ///< b_v, node k's body frame [m/s]
  Vec3 p_body_m = Vec3::Zero();           ///< b_p, node k's body frame [m]
  Vec3 v_world_mps = Vec3::Zero();        ///< c_v = −g_w s, world [m/s]
  Vec3 p_world_m = Vec3::Zero();          ///< c_p = ½ g_w s², world [m]
  Vec3 gyro_radps = Vec3::Zero();         ///< ω at t_k − s, bias-corrected, body [rad/s]

  /// s = 0: the first-order carry with the body rate ω.
  static LidarEndCarry FirstOrder(const Vec3& gyro_radps);
  /// From the IMU deltas (ΔR, Δv, Δp at the node's bias) over [t_k − s, t_k] if s > 0, or over
  /// [t_k, t_k − s] if s < 0; gravity_mps2 is g of g_w = (0, 0, −g).
  static LidarEndCarry FromImu(double td_lin_s, const Mat3& dR, const Vec3& dv_mps, const Vec3& dp_m,
                               const Vec3& gyro_radps, double gravity_mps2);
};

class LidarTimeOffsetFactor final : public ceres::SizedCostFunction<6, 7, 3, 7, 3, 1> {
 public:
  /// T_prev_curr over [t_a, t_b], covariance over [rot; trans], the two ends' carries; fails if
  /// the covariance is not SPD or an input is not finite.
  static Result<std::unique_ptr<LidarTimeOffsetFactor>> Create(const Pose3& T_prev_curr,
                                                               const Mat6& covariance_rot_trans,
                                                               const LidarEndCarry& carry_a,
                                                               const LidarEndCarry& carry_b);
  /// The first-order carry with the increment's mean rate Log(R_m)/interval_s for both ends.
  static Result<std::unique_ptr<LidarTimeOffsetFactor>> CreateFirstOrder(const Pose3& T_prev_curr,
                                                                         const Mat6& covariance_rot_trans,
                                                                         double interval_s);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const LidarEndCarry& carry_a() const { return carry_[0]; }
  const LidarEndCarry& carry_b() const { return carry_[1]; }

 private:
  LidarTimeOffsetFactor(const Pose3& T_prev_curr, const Mat6& sqrt_info, const LidarEndCarry& a,
                        const LidarEndCarry& b)
      : T_meas_inv_(T_prev_curr.Inverse()), sqrt_info_(sqrt_info), carry_{a, b} {}
  Pose3 T_meas_inv_;
  Mat6 sqrt_info_;
  LidarEndCarry carry_[2];
};

}  // namespace roamer::estimation
