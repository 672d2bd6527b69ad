#include "roamer/sim/cubic_spline.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace roamer::sim {

UniformCubicSpline::UniformCubicSpline(double x0, double h, std::vector<double> y)
    : x0_(x0), h_(h), y_(std::move(y)), m_(y_.size(), 0.0) {
  assert(h_ > 0.0 && y_.size() >= 2);
  const size_t n = y_.size();
  if (n < 3) return;
  // Tridiagonal system M[i-1] + 4 M[i] + M[i+1] = 6/h² (y[i+1] − 2 y[i] + y[i-1]), M[0]=M[n-1]=0,
  // solved by the Thomas algorithm on the interior unknowns.
  const size_t k = n - 2;
  std::vector<double> c(k, 0.0), d(k, 0.0);
  const double s = 6.0 / (h_ * h_);
  for (size_t i = 0; i < k; ++i) {
    const double rhs = s * (y_[i + 2] - 2.0 * y_[i + 1] + y_[i]);
    const double denom = 4.0 - (i > 0 ? c[i - 1] : 0.0);
    c[i] = 1.0 / denom;
    d[i] = (rhs - (i > 0 ? d[i - 1] : 0.0)) / denom;
  }
  for (size_t i = k; i-- > 0;) {
    const double next = (i + 1 < k) ? m_[i + 2] : 0.0;
    m_[i + 1] = d[i] - c[i] * next;
  }
}

UniformCubicSpline::Eval UniformCubicSpline::At(double x) const {
  Eval e;
  if (y_.empty()) return e;
  const double u = (x - x0_) / h_;
  const size_t n = y_.size();
  // Outside the grid the end value is held; on the end knots themselves the end polynomial
  // (with its derivatives) still applies.
  if (u < 0.0) {
    e.f = y_.front();
    return e;
  }
  if (u > static_cast<double>(n - 1)) {
    e.f = y_.back();
    return e;
  }
  const size_t i = std::min(static_cast<size_t>(u), n - 2);
  const double b = u - static_cast<double>(i);  // in [0, 1]
  const double a = 1.0 - b;
  const double h2 = h_ * h_;
  const double m0 = m_[i], m1 = m_[i + 1];
  e.f = a * y_[i] + b * y_[i + 1] + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h2 / 6.0;
  e.df = (y_[i + 1] - y_[i]) / h_ + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h_ / 6.0;
  e.d2f = a * m0 + b * m1;
  return e;
}

}  // namespace roamer::sim
