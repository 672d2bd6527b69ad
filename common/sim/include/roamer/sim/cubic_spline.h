#pragma once
// Natural cubic spline through samples on a uniform grid: C2, with exact first and second
// derivatives. The truth trajectory is defined by such splines, so the specific force and angular
// rate the IMU model reads are the exact derivatives of the poses the truth files report.
#include <cstddef>
#include <vector>

namespace roamer::sim {

class UniformCubicSpline {
 public:
  UniformCubicSpline() = default;
  /// Interpolates `y` sampled at x0 + i·h (h > 0, y.size() ≥ 2) with natural end conditions.
  UniformCubicSpline(double x0, double h, std::vector<double> y);

  struct Eval {
    double f = 0.0;    ///< value
    double df = 0.0;   ///< first derivative
    double d2f = 0.0;  ///< second derivative
  };
  /// Value and derivatives at x; outside the grid the end value is held (derivatives 0).
  Eval At(double x) const;
  double x0() const { return x0_; }
  double x_end() const { return x0_ + h_ * static_cast<double>(y_.size() - 1); }
  size_t size() const { return y_.size(); }

 private:
  double x0_ = 0.0;
  double h_ = 1.0;
  std::vector<double> y_;
  std::vector<double> m_;  ///< second derivatives at the knots
};

}  // namespace roamer::sim
