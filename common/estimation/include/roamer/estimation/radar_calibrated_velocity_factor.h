#pragma once
// Radar velocity factor with online calibration: the radar's time offset δt and a small-angle
// correction δφ of its mounting rotation are parameter blocks of their own.
//
// Blocks: pose_i[7], vel_i[3], bias_i[6] of the node preceding the stamp t (as
// radar_velocity_factors.h), td[1] (radar time offset [s]), dphi[3] (mounting correction [rad]).
//
// Time offset (roamer/sim/calibration_error.h convention): a beam stamped t was taken at
// s = t − δt. The IMU-frame velocity at s from the state at t (first order in δt; the IMU
// samples give its derivative, v̇_I = a_c + R(t)ᵀ g_w − ω̄_c × v_I):
//   v_I(s) ≈ y − δt (a_c + g_I − ω̄_c × y),  y = v_I(t) (radar_velocity_factors.h),
//   a_c = a − b_a, ω̄_c = ω̄ − b_g (the IMU's means before t, see the constructor), g_I = R(t)ᵀ g_w.
// The lever-arm term takes ω_c = ω − b_g with ω the gyro the caller passes in the context: the
// smoother passes the rate at the instant the beam was taken, t − δt̂ (radar_terms.cpp: its change
// over δt, δt·ω̇ × p, is first order in δt like δt·v̇); the factor's δt Jacobian holds it fixed.
// Mounting: R_imu_radar = R_nom Exp(δφ), so R_radar_imu = Exp(δφ)ᵀ R_ri,nom = Q.
//   v_R = Q (v_I(s) + ω_c × p_ir),   e = cᵀ v_R − z,  residual = e / σ.
// Jacobians (b = cᵀ Q, M = ∂v_I(s)/∂y = I + δt ω̄_c^; ∂y/∂· as radar_velocity_factors.h):
//   ∂e/∂δθ_i = b M ΔR_itᵀ (R_iᵀ w)^ − δt b ΔR_itᵀ (R_iᵀ g_w)^
//   ∂e/∂v_i  = b M ΔR_itᵀ R_iᵀ
//   ∂e/∂b_a  = b M ΔR_itᵀ ∂Δv/∂b_a + δt b
//   ∂e/∂b_g  = b M (y^ J_b ∂ΔR/∂b_g + ΔR_itᵀ ∂Δv/∂b_g) − δt b g_I^ J_b ∂ΔR/∂b_g + δt b y^ + b p_ir^
//   ∂e/∂δt   = b (ω̄_c × y − a_c − g_I)
//   ∂e/∂δφ   = cᵀ m^ J_r(δφ),  m = Q u, u = v_I(s) + ω_c × p_ir   (Exp(δφ+ε)ᵀ = Exp(−J_r ε) Exp(δφ)ᵀ)
// Pose tangent columns: the pose block's Jacobian is 1×7 in the pose_manifold.h [tangent; 0]
// convention with the tangent [δθ (columns 0–2); δp (columns 3–5)].
// At δt = 0, δφ = 0 the residual and the first three Jacobians equal RadarVelocityFactorBase's.
#include <ceres/sized_cost_function.h>

#include "roamer/core/lie.h"
#include "roamer/estimation/radar_velocity_factors.h"

namespace roamer::estimation {

class RadarCalibratedVelocityFactor final : public ceres::SizedCostFunction<1, 7, 3, 6, 1, 3> {
 public:
  /// c_radar: the measurement direction (forward: +x; radial: −u); z the measured value [m/s];
  /// accel_mps2 [m/s²] and gyro_mean_radps [rad/s] (IMU frame) the accelerometer and the gyro of
  /// the time-offset term v̇_I: the smoother passes their means over the 50 ms before the stamp
  /// (radar_terms.cpp: vibration in instantaneous samples is regressor noise that shrinks δt);
  /// ctx.gyro_radps, the gyro at the instant the beam was taken, is the lever arm's.
  RadarCalibratedVelocityFactor(const Vec3& c_radar, double z_mps, const RadarFactorContext& ctx,
                                const Vec3& accel_mps2, const Vec3& gyro_mean_radps);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  double sigma_mps() const { return sigma_mps_; }

 private:
  Vec3 c_radar_;
  double z_mps_;
  Mat3 R_radar_imu_;
  Vec3 p_imu_radar_;
  Vec3 gyro_radps_;
  Vec3 accel_mps2_;
  Vec3 gyro_mean_radps_;
  ImuPartialDelta partial_;
  Vec3 g_world_;
  double sigma_mps_;
};

}  // namespace roamer::estimation
