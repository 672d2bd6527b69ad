#pragma once
// Prior on a Euclidean calibration block x (radar time offset [s], mounting correction δφ [rad]):
//   r = (x − μ) / σ  per entry,   ∂r/∂x = diag(1/σ).
// The smoother places it once, when the calibration state is created; it is never marginalised
// (it touches no node), so the information it states is counted exactly once.
#include <ceres/cost_function.h>

#include <vector>

namespace roamer::estimation {

class CalibrationPriorFactor final : public ceres::CostFunction {
 public:
  /// mean and sigma have the block's size; every σ > 0.
  CalibrationPriorFactor(std::vector<double> mean, std::vector<double> sigma)
      : mean_(std::move(mean)), sigma_(std::move(sigma)) {
    set_num_residuals(static_cast<int>(mean_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(mean_.size()));
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const size_t n = mean_.size();
    for (size_t i = 0; i < n; ++i) r[i] = (x[0][i] - mean_[i]) / sigma_[i];
    if (J != nullptr && J[0] != nullptr)
      for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < n; ++k) J[0][i * n + k] = i == k ? 1.0 / sigma_[i] : 0.0;
    return true;
  }

 private:
  std::vector<double> mean_, sigma_;
};

}  // namespace roamer::estimation
