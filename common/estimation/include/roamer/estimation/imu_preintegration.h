#pragma once
// On-manifold IMU preintegration (Forster, Carlone, Dellaert, Scaramuzza, "On-Manifold
// Preintegration for Real-Time Visual-Inertial Odometry", IEEE T-RO 2017), the accumulator the
// ImuFactor and the radar factors read (GTSAM's split: the accumulator collects samples, the
// factor only relates states through it).
//
// Model (Forster eq. 27): ω̃ = ω + b_g + η_g,  ã = R_wbᵀ (a_w − g_w) + b_a + η_a.
// Integration: Euler with zero-order hold, i.e. each sample (ã_k, ω̃_k, Δt_k) is held constant
// until the next one, Δt_k being the time TO THE NEXT sample (Forster eq. 37-38):
//   ΔR_{k+1} = ΔR_k Exp((ω̃_k − b̄_g) Δt_k)
//   Δv_{k+1} = Δv_k + ΔR_k (ã_k − b̄_a) Δt_k
//   Δp_{k+1} = Δp_k + Δv_k Δt_k + ½ ΔR_k (ã_k − b̄_a) Δt_k²
// Why Euler, not midpoint: the smoother hands samples with "dt to the next sample", and a node
// boundary then falls on a sample, so a preintegration never needs a sample beyond its interval;
// Forster's noise propagation (A/B below) is derived for exactly this scheme. At 400 Hz the
// discretisation error is O(Δt) (measured in tests/estimation/test_imu.cpp).
//
// Covariance of [δφ, δv, δp] (9×9, ordered [rot, vel, pos]), Forster eq. 62-63:
//   Σ_{k+1} = A_k Σ_k A_kᵀ + B_k Σ_η B_kᵀ,
//   A_k = [ ΔR_{k,k+1}ᵀ            0      0
//          −ΔR_k (ã_k−b̄_a)^ Δt     I      0
//          −½ΔR_k (ã_k−b̄_a)^ Δt²   IΔt    I ],
//   B_k = [ J_r^k Δt   0        ;  0   ΔR_k Δt ;  0   ½ΔR_k Δt² ]   on [η_gd; η_ad],
//   Cov(η_gd) = σ_g²/Δt I,  Cov(η_ad) = σ_a²/Δt I   (continuous densities → discrete, eq. 47),
//   plus σ_int² Δt I on the position block (see ImuNoiseParams::integration_noise_density).
// Bias Jacobians (Forster App. B, eq. 69-71 recursions):
//   ∂ΔR/∂b_g ← ΔR_{k,k+1}ᵀ ∂ΔR/∂b_g − J_r^k Δt
//   ∂Δv/∂b_a ← ∂Δv/∂b_a − ΔR_k Δt,  ∂Δv/∂b_g ← ∂Δv/∂b_g − ΔR_k (ã_k−b̄_a)^ ∂ΔR/∂b_g Δt
//   ∂Δp/∂b_a ← ∂Δp/∂b_a + ∂Δv/∂b_a Δt − ½ΔR_k Δt²
//   ∂Δp/∂b_g ← ∂Δp/∂b_g + ∂Δv/∂b_g Δt − ½ΔR_k (ã_k−b̄_a)^ ∂ΔR/∂b_g Δt²
// First-order bias correction (Forster eq. 44): with δb = b − b̄,
//   ΔR(b_g) = ΔR̃ Exp(∂ΔR/∂b_g δb_g),  Δv(b) = Δṽ + ∂Δv/∂b_a δb_a + ∂Δv/∂b_g δb_g,  Δp likewise.
// When the bias estimate moves far from b̄ (ShouldRepropagate), the first-order correction loses
// accuracy: the smoother calls Repropagate(b) which re-integrates the kept raw samples at b.
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::estimation {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat15 = Eigen::Matrix<double, 15, 15>;

/// Continuous-time IMU noise densities (Forster eq. 27 and 47).
struct ImuNoiseParams {
  double gyro_noise_density = 1.2217e-4;  ///< σ_g [rad/s/√Hz]
  double accel_noise_density = 5.886e-4;  ///< σ_a [m/s²/√Hz]
  double gyro_random_walk = 2.0e-6;       ///< σ_bg, gyro bias random walk [rad/s²/√Hz]
  double accel_random_walk = 2.0e-5;      ///< σ_ba, accel bias random walk [m/s³/√Hz]
  /// σ_int: position integration noise [m/√Hz], added as σ_int²·Δt to the position block per
  /// step (GTSAM's integrationCovariance). It models the zero-order-hold discretisation error and
  /// keeps a one-sample preintegration's covariance invertible (its [δv, δp] block is rank 3).
  double integration_noise_density = 1e-4;
  Status Validate() const;
};

/// One raw IMU sample as integrated: held constant for dt_s (time to the next sample).
struct ImuIntegrationSample {
  Vec3 accel_mps2 = Vec3::Zero();  ///< specific force, IMU frame [m/s²]
  Vec3 gyro_radps = Vec3::Zero();  ///< angular rate, IMU frame [rad/s]
  double dt_s = 0.0;               ///< hold time to the next sample [s]
};

class ImuPreintegration {
 public:
  /// What an accumulator keeps beside the deltas, their covariance and bias Jacobians.
  enum class Keep {
    kAll,         ///< the raw samples (Repropagate) and sqrt_information(), for the ImuFactor
    kDeltasOnly,  ///< neither: for ImuPartialDelta::From, which reads only the deltas (the
                  ///< 9×9 Cholesky of every step is most of a step's cost); Repropagate and
                  ///< sqrt_information() are not available
  };
  ImuPreintegration(const Vec3& ba_lin, const Vec3& bg_lin, const ImuNoiseParams& noise,
                    Keep keep = Keep::kAll);

  /// Adds one sample held for dt_s. Samples with dt_s ≤ 0 or non-finite values are ignored and
  /// counted (rejected_samples()); the caller checks order and duplicates by stamp.
  void Integrate(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt_s);
  /// Integrate() of each sample in order, sqrt_information() formed once at the end: the same
  /// result bit for bit (S depends only on the final Σ and Δt), without a Cholesky per sample.
  void Integrate(const std::vector<ImuIntegrationSample>& samples);
  /// Re-integrates all kept raw samples with new linearisation biases.
  void Repropagate(const Vec3& ba, const Vec3& bg);
  /// True if |b_a − b̄_a| > ba_threshold or |b_g − b̄_g| > bg_threshold (Euclidean norms).
  bool ShouldRepropagate(const Vec3& ba, const Vec3& bg, double ba_threshold_mps2,
                         double bg_threshold_radps) const;

  double dt_s() const { return dt_s_; }   ///< integrated time [s]
  const Mat3& dR() const { return dR_; }  ///< ΔR̃_ij at the linearisation biases
  const Vec3& dv() const { return dv_; }  ///< Δṽ_ij [m/s] (frame i)
  const Vec3& dp() const { return dp_; }  ///< Δp̃_ij [m] (frame i)
  /// Covariance of [δφ, δv, δp] [rad², (m/s)², m²].
  const Mat9& covariance() const { return cov_; }
  const Mat3& dR_dbg() const { return dR_dbg_; }  ///< ∂ΔR/∂b_g (right-perturbation) [s]
  const Mat3& dv_dba() const { return dv_dba_; }  ///< ∂Δv/∂b_a [s]
  const Mat3& dv_dbg() const { return dv_dbg_; }  ///< ∂Δv/∂b_g [m/s / (rad/s)]
  const Mat3& dp_dba() const { return dp_dba_; }  ///< ∂Δp/∂b_a [s²]
  const Mat3& dp_dbg() const { return dp_dbg_; }  ///< ∂Δp/∂b_g [m / (rad/s)]
  const Vec3& ba_lin() const { return ba_lin_; }  ///< b̄_a used for integration [m/s²]
  const Vec3& bg_lin() const { return bg_lin_; }  ///< b̄_g used for integration [rad/s]
  const ImuNoiseParams& noise() const { return noise_; }
  const std::vector<ImuIntegrationSample>& samples() const { return samples_; }
  int rejected_samples() const { return rejected_; }

  /// ΔR(b_g) = ΔR̃ Exp(∂ΔR/∂b_g (b_g − b̄_g)).
  Mat3 CorrectedDeltaR(const Vec3& bg) const;
  Vec3 CorrectedDeltaV(const Vec3& ba, const Vec3& bg) const;
  Vec3 CorrectedDeltaP(const Vec3& ba, const Vec3& bg) const;

  /// Square-root information S (SᵀS = Σ⁻¹) of the 15-vector the ImuFactor weights:
  /// [δφ, δv, δp, b_a,j − b_a,i, b_g,j − b_g,i], the last two with Cov = σ²_b·Δt·I (random walk).
  /// Structure: blockdiag(S₉ lower triangular, diagonal 6×6) — the ImuFactor relies on it.
  /// Kept up to date by Integrate/Repropagate. If dt_s() == 0 it is a large finite diagonal.
  const Mat15& sqrt_information() const { return sqrt_info_; }

 private:
  void Reset();
  void Step(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt_s);
  /// Step() of a valid sample, kept (kAll) for Repropagate; false (counted) for a rejected one.
  bool StepAndKeep(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt_s);
  void UpdateSqrtInformation();

  Vec3 ba_lin_, bg_lin_;
  ImuNoiseParams noise_;
  double dt_s_ = 0.0;
  Mat3 dR_;
  Vec3 dv_, dp_;
  Mat9 cov_;
  Mat3 dR_dbg_, dv_dba_, dv_dbg_, dp_dba_, dp_dbg_;
  Mat15 sqrt_info_;
  std::vector<ImuIntegrationSample> samples_;
  int rejected_ = 0;
  Keep keep_ = Keep::kAll;
};

/// The part of a preintegration the radar factors need, copied by value so a factor does not
/// depend on the accumulator's lifetime: from node i to a measurement time t inside [t_i, t_j].
struct ImuPartialDelta {
  double dt_s = 0.0;                ///< t − t_i [s]
  Mat3 dR = Mat3::Identity();       ///< ΔR̃_it
  Vec3 dv = Vec3::Zero();           ///< Δṽ_it [m/s]
  Mat3 dR_dbg = Mat3::Zero();       ///< ∂ΔR_it/∂b_g
  Mat3 dv_dba = Mat3::Zero();       ///< ∂Δv_it/∂b_a
  Mat3 dv_dbg = Mat3::Zero();       ///< ∂Δv_it/∂b_g
  Vec3 ba_lin = Vec3::Zero();       ///< b̄_a [m/s²]
  Vec3 bg_lin = Vec3::Zero();       ///< b̄_g [rad/s]
  Mat6 cov_rot_vel = Mat6::Zero();  ///< covariance of [δφ, δv] [rad², (m/s)²]

  /// Δt = 0: the measurement sits on the node (the paper's factor).
  static ImuPartialDelta AtNode() { return {}; }
  static ImuPartialDelta From(const ImuPreintegration& pre);
};

}  // namespace roamer::estimation
