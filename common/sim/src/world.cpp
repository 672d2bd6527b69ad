#include "roamer/sim/world.h"

namespace roamer::sim {

// Default: the normal of the height field from central differences (step 5 cm, shorter than the
// shortest terrain feature a model should have). Models with analytic gradients override it.
Vec3 TerrainModel::Normal(double x_m, double y_m) const {
  constexpr double kStep = 0.05;
  const double dh_dx = (Height(x_m + kStep, y_m) - Height(x_m - kStep, y_m)) / (2.0 * kStep);
  const double dh_dy = (Height(x_m, y_m + kStep) - Height(x_m, y_m - kStep)) / (2.0 * kStep);
  return Vec3(-dh_dx, -dh_dy, 1.0).normalized();
}

}  // namespace roamer::sim
