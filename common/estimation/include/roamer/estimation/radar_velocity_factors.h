#pragma once
// Radar velocity factors: the paper's forward-velocity factor ("Radar Measurements", e_R) and
// the full radial-speed factor along the beam bearing (the paper's "Limitations": it adds the
// lateral and vertical information the forward factor discards).
//
// Parameter blocks: pose_i[7], vel_i[3], bias_i[6] of the node i PRECEDING the measurement time
// t (t_i ≤ t < t_{i+1}). The state at t comes from the partial preintegration i → t
// (ImuPartialDelta, Forster eq. 44 first-order bias correction; δb = b_i − b̄):
//   R(t) = R_i ΔR_it(b_g),   ΔR_it(b_g) = ΔR̃ Exp(∂ΔR/∂b_g δb_g)
//   v(t) = v_i + g_w Δt + R_i Δv_it(b),   Δv_it(b) = Δṽ + ∂Δv/∂b_a δb_a + ∂Δv/∂b_g δb_g
// so the velocity in the IMU frame at t is
//   v_I = ΔR_itᵀ (R_iᵀ (v_i + g_w Δt) + Δv_it)
// and the radar velocity (the paper's eq. for _R v_WR, ω from the gyro sample at t):
//   v_R = R_ri (v_I + (ω − b_g) × p_ir),      R_ri = R_radar_imu, p_ir = p_imu_radar.
// Residual, with c the measurement direction in the radar frame:
//   forward (paper):  c = s_xᵀ = [1 0 0]ᵀ,  z = v_fwd = −v_d / cos(az)
//   radial:           c = −u(az, el)        z = v_d                  (RadarBearing, v_d = −uᵀ v_R)
//   e = cᵀ v_R − z,   residual = e / σ,  σ² = σ_meas² (+ optional partial-preintegration term)
// When the measurement sits on the node, Δt = 0, ΔR = I, Δv = 0 and e is exactly the paper's.
//
// Jacobians w.r.t. the pose tangent [δθ; δp] (pose_manifold.h; R_i ← R_i Exp(δθ), p ← p + δp;
// a = cᵀ R_ri, 1×3;
// y = ΔR_itᵀ (R_iᵀ w + Δv_it), w = v_i + g_w Δt; J_b = J_r(∂ΔR/∂b_g δb_g)):
//   ∂e/∂δθ_i = a ΔR_itᵀ (R_iᵀ w)^              (Δt = 0: s_x R_ri (R_iw v)^, the paper's)
//   ∂e/∂δp   = 0
//   ∂e/∂v_i  = a ΔR_itᵀ R_iᵀ                   (Δt = 0: s_x R_ri R_iw, the paper's)
//   ∂e/∂b_a  = a ΔR_itᵀ ∂Δv/∂b_a
//   ∂e/∂b_g  = a ( y^ J_b ∂ΔR/∂b_g + ΔR_itᵀ ∂Δv/∂b_g + p_ir^ )  (Δt = 0: s_x R_ri p_ir^, paper's)
// (y^ comes from ΔR(b_g+ε)ᵀ = Exp(−J_b ∂ΔR/∂b_g ε) ΔRᵀ; p_ir^ from (ω − b_g) × p = p^ b_g − p^ ω.)
// The signs were verified against numeric differentiation (tests/estimation/test_factors.cpp).
//
// Optional extra variance from the partial preintegration noise (ΔR̃ = ΔR Exp(δφ), Δṽ = Δv + δv):
//   σ²_extra = J_n Σ_[φ,v] J_nᵀ,  J_n = [a y^, a ΔR_itᵀ], with y ≈ v_imu_mps_for_noise (the
//   caller's best guess of the IMU-frame velocity at t; zero drops the rotation part).
// Both factors are wrapped in a Huber loss by the smoother (the paper's choice).
#include <ceres/sized_cost_function.h>

#include "roamer/core/lie.h"
#include "roamer/estimation/imu_preintegration.h"

namespace roamer::estimation {

/// Everything a radar factor needs besides the measured value, copied by value.
struct RadarFactorContext {
  Pose3 T_imu_radar;               ///< radar frame in the IMU frame (R_ir, p_ir [m])
  Vec3 gyro_radps = Vec3::Zero();  ///< raw gyro sample at the measurement time, IMU frame [rad/s]
  ImuPartialDelta partial;         ///< node i → measurement time (AtNode() if on the node)
  double gravity_mps2 = 9.80665;   ///< g of g_w = (0, 0, −g) [m/s²]
  double sigma_mps = 0.1;          ///< measurement standard deviation [m/s]
  bool add_partial_variance = false;        ///< add σ²_extra from partial.cov_rot_vel
  Vec3 v_imu_mps_for_noise = Vec3::Zero();  ///< approx. IMU-frame velocity at t, for σ²_extra [m/s]
};

/// The σ [m/s] of a radar factor along direction c_radar: the measurement's, plus (when
/// ctx.add_partial_variance) the preintegrated rotation/velocity uncertainty projected on c.
double RadarFactorSigma(const Vec3& c_radar, const RadarFactorContext& ctx);

/// Shared model: e = cᵀ R_ri (v_I(t) + (ω − b_g) × p_ir) − z. Not used directly.
class RadarVelocityFactorBase : public ceres::SizedCostFunction<1, 7, 3, 6> {
 public:
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  /// σ actually used (measurement ⊕ optional preintegration part) [m/s].
  double sigma_mps() const { return sigma_mps_; }
  /// The direction c in the radar frame and the measured value z [m/s].
  const Vec3& direction_radar() const { return c_radar_; }
  double measured_mps() const { return z_mps_; }

 protected:
  RadarVelocityFactorBase(const Vec3& c_radar, double z_mps, const RadarFactorContext& ctx);

 private:
  Vec3 c_radar_;
  double z_mps_;
  Mat3 R_radar_imu_;
  Vec3 p_imu_radar_;
  Vec3 gyro_radps_;
  ImuPartialDelta partial_;
  Vec3 g_world_;
  double sigma_mps_;
};

/// The paper's forward-velocity factor: z = forward speed −v_d/cos(az) [m/s].
class RadarForwardVelocityFactor final : public RadarVelocityFactorBase {
 public:
  RadarForwardVelocityFactor(double forward_speed_mps, const RadarFactorContext& ctx)
      : RadarVelocityFactorBase(Vec3::UnitX(), forward_speed_mps, ctx) {}
};

/// The radial-speed factor along the unit bearing u (radar frame; RadarBearing(az, el)):
/// z = v_d = −uᵀ v_R [m/s].
class RadarRadialSpeedFactor final : public RadarVelocityFactorBase {
 public:
  RadarRadialSpeedFactor(double radial_speed_mps, const Vec3& bearing_radar,
                         const RadarFactorContext& ctx)
      : RadarVelocityFactorBase(-bearing_radar.normalized(), radial_speed_mps, ctx) {}
};

}  // namespace roamer::estimation
