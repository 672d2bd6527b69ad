#pragma once
// Interfaces between the parts of the simulator: the terrain, the vehicle's true trajectory and
// the objects the radar sees. The drive (terrain, route, vehicle dynamics, IMU, LiDAR odometry) and
// the radar scene/beam synthesis are separate parts that meet only here.
//
// World frame W: x east, y north, z up; gravity (0, 0, −g). The IMU frame I: x forward, y left,
// z up. Time t_s is seconds since the start of the drive; absolute stamps are
// t0_ns + SecondsToNs(t_s) (t0 in the dataset manifest).
#include <cstdint>
#include <vector>

#include "roamer/core/lie.h"

namespace roamer::sim {

/// Height field z = h(x, y) of the ground in the world frame.
class TerrainModel {
 public:
  virtual ~TerrainModel() = default;
  /// Ground height at (x, y) [m].
  virtual double Height(double x_m, double y_m) const = 0;
  /// Upward unit normal at (x, y).
  virtual Vec3 Normal(double x_m, double y_m) const;
  /// Radar reflectivity of the ground surface at (x, y) relative to bare soil (1 = soil,
  /// < 1 smooth/wet, > 1 rough/vegetated); lets the scene vary clutter by material.
  virtual double Reflectivity(double x_m, double y_m) const { return 1.0; }
};

/// The exact kinematic state of the IMU at one instant.
struct TruthState {
  double t_s = 0.0;                   ///< seconds since the start of the drive
  Pose3 T_world_imu;                  ///< IMU pose in world
  Vec3 v_world_mps = Vec3::Zero();    ///< IMU velocity in world [m/s]
  Vec3 a_world_mps2 = Vec3::Zero();   ///< IMU kinematic acceleration in world [m/s²]
  Vec3 omega_imu_radps = Vec3::Zero();///< angular rate, IMU frame [rad/s]
  /// Specific force the IMU measures (R_world_imuᵀ (a − g_world)) [m/s²], noise-free.
  Vec3 specific_force_imu_mps2 = Vec3::Zero();
  Vec3 v_imu_mps() const { return T_world_imu.R.transpose() * v_world_mps; }
};

/// The vehicle's true trajectory, queryable at any time in [0, duration].
class TruthTrajectory {
 public:
  virtual ~TruthTrajectory() = default;
  virtual TruthState At(double t_s) const = 0;
  virtual double duration_s() const = 0;
};

/// A discrete static reflector the radar can see.
struct StaticReflector {
  Vec3 p_world_m = Vec3::Zero();  ///< centre of the reflector [m]
  double rcs_m2 = 1.0;            ///< radar cross-section [m²]
  double radius_m = 0.3;          ///< physical extent (spreads the return over range bins)
  uint8_t kind = 0;               ///< 0 rock, 1 bush, 2 tree trunk, 3 post
};

/// A moving object (another vehicle, animal) with a constant-velocity path segment.
struct MovingReflector {
  Vec3 p0_world_m = Vec3::Zero();  ///< position at t_start_s
  Vec3 v_world_mps = Vec3::Zero(); ///< its own velocity
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  double rcs_m2 = 5.0;
};

}  // namespace roamer::sim
