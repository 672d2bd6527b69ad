#pragma once
// Drive: one simulated drive, rebuilt deterministically from (scenario, vehicle, seed) in a few
// tens of milliseconds, so every consumer (dataset writer, radar beam source, tests) sees the
// same terrain and the same truth.
//
// How it is built (Drive::Build):
//  1. Path: centripetal Catmull-Rom through the waypoints, resampled every 0.1 m, Gaussian
//     smoothed (σ = path_smoothing_m), then a natural cubic spline r(u): C2, continuous curvature.
//  2. Speed: target speed per arc length, capped by √(a_lat,max/|κ|), forward/backward passes
//     with the accel/brake limits, holds at stops; then the speed over time is convolved with a
//     raised-cosine window (speed_smoothing_s) so acceleration is C1 and jerk bounded.
//  3. Body: yaw = course + sideslip (∝ lateral acceleration); the ground plane under the four
//     wheels (wheelbase × track) gives heave/pitch/roll inputs, plus body roll and squat from the
//     lateral/longitudinal acceleration; a damped second-order suspension per axis filters them,
//     so ride height, pitch and roll vary with the bumps.
//  4. Truth: x, y, z, roll, pitch, yaw sampled at 400 Hz and interpolated by natural cubic
//     splines in time. Velocity, acceleration and body rate are the splines' exact derivatives,
//     so the specific force R_wiᵀ(a_w − g_w), g_w = (0, 0, −g), integrates back to the poses
//     (no Coriolis, no earth rate: W is an inertial local frame x east, y north, z up).
#include <cstdint>
#include <memory>
#include <vector>

#include "roamer/core/status.h"
#include "roamer/core/vehicle.h"
#include "roamer/sim/procedural_terrain.h"
#include "roamer/sim/scenario.h"
#include "roamer/sim/world.h"

namespace roamer::sim {

/// Figures of a drive, printed by the simulator tool and checked by tests.
struct DriveStats {
  double distance_m = 0.0;            ///< 3-D distance travelled by the IMU [m]
  double top_speed_mps = 0.0;         ///< max |v_world| [m/s]
  double duration_s = 0.0;            ///< [s]
  double rest_share = 0.0;            ///< share of time with |v| < 0.05 m/s [-]
  double max_lat_accel_mps2 = 0.0;    ///< max |lateral acceleration| of the path [m/s²]
  double rms_vert_accel_mps2 = 0.0;   ///< RMS of the vertical kinematic acceleration [m/s²]
  double max_abs_roll_rad = 0.0;      ///< [rad]
  double max_abs_pitch_rad = 0.0;     ///< [rad]
  double min_height_m = 0.0;          ///< min IMU z [m]
  double max_height_m = 0.0;          ///< max IMU z [m]
  double ride_height_min_m = 0.0;     ///< min IMU height above the terrain [m]
  double ride_height_max_m = 0.0;     ///< max IMU height above the terrain [m]
  double end_to_start_m = 0.0;        ///< horizontal distance between end and start [m]
};

class Drive {
 public:
  /// Builds the drive; an error names what is wrong with the scenario.
  static Result<Drive> Build(const ScenarioParams& scenario, const VehicleParams& vehicle,
                             uint64_t seed);

  const TerrainModel& terrain() const;
  const ProceduralTerrain& procedural_terrain() const;
  const TruthTrajectory& truth() const;
  /// World xyz of the path centre line on the ground, about every 1 m (z = terrain height).
  std::vector<Vec3> route_polyline() const;
  double duration_s() const;
  /// Host epoch of t_s = 0 [ns].
  int64_t t0_ns() const;
  double gravity_mps2() const;
  uint64_t seed() const;
  const ScenarioParams& scenario() const;
  DriveStats Stats() const;

  /// Speed along the path at t [m/s] (exact derivative of the time-parameterised arc length).
  double SpeedAt(double t_s) const;
  /// Arc length along the path travelled by t [m].
  double DistanceAt(double t_s) const;
  /// Terrain roughness under the vehicle at t (ProceduralTerrain::Roughness) [-].
  double RoughnessAt(double t_s) const;

 private:
  struct Impl;
  explicit Drive(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace roamer::sim
