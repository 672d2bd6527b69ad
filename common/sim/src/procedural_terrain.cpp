#include "roamer/sim/procedural_terrain.h"

#include <algorithm>
#include <cmath>

#include "roamer/sim/random.h"

namespace roamer::sim {

ProceduralTerrain::ProceduralTerrain(const TerrainParams& params, uint64_t seed) : params_(params) {
  RandomStream rng(seed, "terrain");
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, rng.Uniform()); };
  for (int i = 0; i < params_.hill_components; ++i) {
    const double lambda = log_uniform(params_.hill_wavelength_min_m, params_.hill_wavelength_max_m);
    const double dir = rng.Uniform(0.0, 2.0 * M_PI);
    const double k = 2.0 * M_PI / lambda;
    hills_.push_back({k * std::cos(dir), k * std::sin(dir),
                      params_.hill_amplitude_m * rng.Uniform(0.5, 1.0), rng.Uniform(0.0, 2.0 * M_PI)});
  }
  for (int i = 0; i < params_.bump_components; ++i) {
    // Stratified wavelengths so every octave of the 0.5–5 m band is present whatever the seed.
    const double f = (i + rng.Uniform()) / std::max(1, params_.bump_components);
    const double lambda = params_.bump_wavelength_min_m *
                          std::pow(params_.bump_wavelength_max_m / params_.bump_wavelength_min_m, f);
    const double dir = rng.Uniform(0.0, 2.0 * M_PI);
    const double k = 2.0 * M_PI / lambda;
    const double a = params_.bump_amplitude_1m_m * std::pow(lambda, params_.bump_spectrum_exponent) *
                     rng.Uniform(0.6, 1.0);
    bumps_.push_back({k * std::cos(dir), k * std::sin(dir), a, rng.Uniform(0.0, 2.0 * M_PI)});
  }
  for (int i = 0; i < 2; ++i) {
    const double lambda = params_.patch_wavelength_m * rng.Uniform(0.8, 1.25);
    const double dir = rng.Uniform(0.0, 2.0 * M_PI);
    const double k = 2.0 * M_PI / lambda;
    patches_.push_back({k * std::cos(dir), k * std::sin(dir), 0.5, rng.Uniform(0.0, 2.0 * M_PI)});
  }
}

double ProceduralTerrain::Sum(const std::vector<Wave>& waves, double x, double y, double* gx,
                              double* gy) const {
  double h = 0.0;
  *gx = 0.0;
  *gy = 0.0;
  for (const Wave& w : waves) {
    const double arg = w.kx * x + w.ky * y + w.phase_rad;
    h += w.amplitude_m * std::cos(arg);
    const double s = -w.amplitude_m * std::sin(arg);
    *gx += s * w.kx;
    *gy += s * w.ky;
  }
  return h;
}

double ProceduralTerrain::Patch(double x, double y, double* gx, double* gy) const {
  const double p = Sum(patches_, x, y, gx, gy);  // in [−1, 1]
  *gx *= params_.patch_depth;
  *gy *= params_.patch_depth;
  return 1.0 + params_.patch_depth * p;
}

double ProceduralTerrain::Steps(double x, double y, double* gx, double* gy) const {
  double h = 0.0;
  *gx = 0.0;
  *gy = 0.0;
  for (const ElevationStep& s : params_.steps) {
    const double n = std::hypot(s.dir_x, s.dir_y);
    const double ux = s.dir_x / n, uy = s.dir_y / n;
    const double d = ((x - s.x_m) * ux + (y - s.y_m) * uy) / s.width_m;
    const double t = std::tanh(d);
    h += -s.drop_m * 0.5 * (1.0 + t);
    const double dd = -s.drop_m * 0.5 * (1.0 - t * t) / s.width_m;
    *gx += dd * ux;
    *gy += dd * uy;
  }
  return h;
}

double ProceduralTerrain::HeightAndGradient(double x, double y, double* dh_dx, double* dh_dy) const {
  double hx, hy, sx, sy, bx, by, px, py;
  const double hills = Sum(hills_, x, y, &hx, &hy);
  const double steps = Steps(x, y, &sx, &sy);
  const double bumps = Sum(bumps_, x, y, &bx, &by);
  const double patch = Patch(x, y, &px, &py);
  const double r = params_.roughness;
  *dh_dx = hx + sx + r * (patch * bx + px * bumps);
  *dh_dy = hy + sy + r * (patch * by + py * bumps);
  return hills + steps + r * patch * bumps;
}

double ProceduralTerrain::Height(double x_m, double y_m) const {
  double gx, gy;
  return HeightAndGradient(x_m, y_m, &gx, &gy);
}

Vec3 ProceduralTerrain::Normal(double x_m, double y_m) const {
  double gx, gy;
  HeightAndGradient(x_m, y_m, &gx, &gy);
  return Vec3(-gx, -gy, 1.0).normalized();
}

double ProceduralTerrain::Roughness(double x_m, double y_m) const {
  double gx, gy;
  return params_.roughness * Patch(x_m, y_m, &gx, &gy);
}

double ProceduralTerrain::Reflectivity(double x_m, double y_m) const {
  return std::max(0.2, 0.6 + 0.4 * Roughness(x_m, y_m));
}

double ProceduralTerrain::SmoothHeight(double x_m, double y_m) const {
  double gx, gy;
  return Sum(hills_, x_m, y_m, &gx, &gy) + Steps(x_m, y_m, &gx, &gy);
}

}  // namespace roamer::sim
