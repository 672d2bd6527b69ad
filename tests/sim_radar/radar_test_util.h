#pragma once
// Simple terrains, vehicle and states for the radar synthesis tests (no dependency on the drive).
#include <cmath>
#include <vector>

#include "roamer/core/vehicle.h"
#include "roamer/sim/radar_scene.h"
#include "roamer/sim/world.h"

namespace roamer::sim::test {

constexpr double kDeg = M_PI / 180.0;

class FlatTerrain : public TerrainModel {
 public:
  explicit FlatTerrain(double h = 0.0) : h_(h) {}
  double Height(double, double) const override { return h_; }

 private:
  double h_;
};

/// Plane z = a x + b y.
class SlopedTerrain : public TerrainModel {
 public:
  SlopedTerrain(double a, double b) : a_(a), b_(b) {}
  double Height(double x, double y) const override { return a_ * x + b_ * y; }

 private:
  double a_, b_;
};

/// Gentle hills with 20–40 cm bumps.
class BumpyTerrain : public TerrainModel {
 public:
  double Height(double x, double y) const override {
    return 0.8 * std::sin(0.03 * x + 0.4) * std::cos(0.025 * y) + 0.15 * std::sin(0.9 * x + 0.3 * y) +
           0.1 * std::sin(1.7 * y - 0.6 * x + 1.0);
  }
  double Reflectivity(double x, double) const override { return 0.8 + 0.4 * (std::sin(0.05 * x) > 0); }
};

/// Flat to x = crest_x, then falls away at `drop` (slope) beyond it: the ground past the crest
/// is hidden from a radar a metre or two above the flat part.
class CrestTerrain : public TerrainModel {
 public:
  CrestTerrain(double crest_x, double drop) : cx_(crest_x), drop_(drop) {}
  double Height(double x, double) const override { return x < cx_ ? 0.0 : -drop_ * (x - cx_); }

 private:
  double cx_, drop_;
};

/// The vehicle of config/vehicle.yaml (radar 1.2 m ahead, 0.35 m up, pitched down 2°).
inline VehicleParams TestVehicle() {
  VehicleParams v;
  v.T_imu_radar.R = FromRollPitchYaw(0.0, 2.0 * kDeg, 0.0);
  v.T_imu_radar.p = Vec3(1.20, 0.05, 0.35);
  v.T_imu_lidar.R = FromRollPitchYaw(0.0, 0.0, 90.0 * kDeg);
  v.T_imu_lidar.p = Vec3(0.40, 0.0, 0.90);
  return v;
}

/// IMU `height_m` above the terrain at (x, y), attitude roll/pitch/yaw, body velocity v_imu and
/// body rate omega.
inline TruthState MakeState(const TerrainModel& terrain, double x, double y, double height_m, double roll,
                            double pitch, double yaw, const Vec3& v_imu_mps, const Vec3& omega_radps,
                            double t_s = 1.0) {
  TruthState s;
  s.t_s = t_s;
  s.T_world_imu.R = FromRollPitchYaw(roll, pitch, yaw);
  s.T_world_imu.p = Vec3(x, y, terrain.Height(x, y) + height_m);
  s.v_world_mps = s.T_world_imu.R * v_imu_mps;
  s.omega_imu_radps = omega_radps;
  return s;
}

/// Parameters with only the deterministic ground clutter left (no noise, speckle, leakage,
/// interference, window or antenna sidelobes, objects, movers).
inline RadarSimParams CleanParams() {
  RadarSimParams p;
  p.noise_enabled = false;
  p.speckle_enabled = false;
  p.objects_enabled = false;
  p.movers_enabled = false;
  p.window_sidelobes_enabled = false;
  p.antenna_sidelobes_enabled = false;
  p.leakage_enabled = false;
  p.interference_enabled = false;
  return p;
}

/// A straight route along +x through the origin, 1 m spacing.
inline std::vector<Vec3> StraightRoute(const TerrainModel& t, double x0, double x1) {
  std::vector<Vec3> r;
  for (double x = x0; x <= x1; x += 1.0) r.emplace_back(x, 0.0, t.Height(x, 0.0));
  return r;
}

}  // namespace roamer::sim::test
