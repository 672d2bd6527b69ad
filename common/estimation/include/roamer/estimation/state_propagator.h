#pragma once
// IMU-rate output: strapdown integration of the newest optimised node's state with each IMU sample
// (biases held), and first-order propagation of the error-state covariance so the published
// uncertainty grows between solves instead of pretending the optimised value still holds.
//
//   R' = R Exp((ω − b_g) dt),  v' = v + (R (f − b_a) + g) dt,  p' = p + v dt + ½ (R (f − b_a) + g) dt²
// Error state x = [δθ (body, right perturbation); δp (world); δv (world)]:
//   δθ' = Exp(−ω̂ dt) δθ + Jr dt n_g
//   δp' = δp + dt δv − ½ dt² R [f̂]× δθ
//   δv' = δv − dt R [f̂]× δθ + dt R n_a
// with white-noise densities from ImuNoiseSpec (Forster et al. 2017, eq. 59-63 in discrete form).
#include <Eigen/Core>

#include "roamer/core/vehicle.h"
#include "roamer/estimation/estimator_state.h"

namespace roamer::estimation {

using Mat9 = Eigen::Matrix<double, 9, 9>;

class StatePropagator {
 public:
  explicit StatePropagator(const ImuNoiseSpec& noise) : noise_(noise) {}

  /// Sets the base state (its covariance fields give the initial error covariance; pose–velocity
  /// cross terms are taken as zero).
  void Reset(const EstimatorState& s);
  /// Integrates one interval with bias-uncorrected measurements.
  void Integrate(const Vec3& accel_mps2, const Vec3& gyro_radps, double dt_s);
  /// Moves the output stamp (after integrating up to it).
  void set_stamp(int64_t stamp_ns) { state_.stamp_ns = stamp_ns; }
  /// The current state with covariance written into its fields.
  EstimatorState state() const;
  /// Full 9x9 error covariance [δθ; δp; δv].
  const Mat9& covariance() const { return P_; }

 private:
  ImuNoiseSpec noise_;
  EstimatorState state_;
  Mat9 P_ = Mat9::Identity();
};

}  // namespace roamer::estimation
