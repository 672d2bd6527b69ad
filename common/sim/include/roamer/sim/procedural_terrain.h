#pragma once
// ProceduralTerrain: the height field of a scenario (TerrainParams), deterministic from the seed.
// h(x, y) = Σ hills + Σ elevation steps + g(x, y) · Σ bumps, with g the roughness patchiness.
// All terms are sinusoids or tanh, so heights and gradients are analytic and smooth (C∞): the
// vehicle's suspension input and the radar's ground clutter see the same surface.
#include <cstdint>
#include <vector>

#include "roamer/sim/scenario.h"
#include "roamer/sim/world.h"

namespace roamer::sim {

class ProceduralTerrain : public TerrainModel {
 public:
  ProceduralTerrain(const TerrainParams& params, uint64_t seed);

  double Height(double x_m, double y_m) const override;
  Vec3 Normal(double x_m, double y_m) const override;
  /// Rough patches scatter more than smooth ground: 0.6 + 0.4·g(x, y)·roughness (≥ 0.2).
  double Reflectivity(double x_m, double y_m) const override;

  /// Height and its gradient (∂h/∂x, ∂h/∂y).
  double HeightAndGradient(double x_m, double y_m, double* dh_dx, double* dh_dy) const;
  /// Local bump gain g(x, y)·roughness [-]: 0 on smooth ground, ~1 on a nominal rough trail.
  double Roughness(double x_m, double y_m) const;
  /// Height without the bumps (hills and steps only) [m].
  double SmoothHeight(double x_m, double y_m) const;

 private:
  struct Wave {
    double kx = 0.0, ky = 0.0;  ///< wave vector [rad/m]
    double amplitude_m = 0.0;
    double phase_rad = 0.0;
  };
  double Sum(const std::vector<Wave>& waves, double x, double y, double* gx, double* gy) const;
  double Patch(double x, double y, double* gx, double* gy) const;
  double Steps(double x, double y, double* gx, double* gy) const;

  TerrainParams params_;
  std::vector<Wave> hills_;
  std::vector<Wave> bumps_;
  std::vector<Wave> patches_;  ///< unit-amplitude waves of the patchiness field
};

}  // namespace roamer::sim
