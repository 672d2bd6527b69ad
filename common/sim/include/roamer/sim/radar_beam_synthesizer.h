#pragma once
// Deterministic synthesis of EchoDrive beams: 12 range-Doppler maps (3 × 4 pixels of
// 256 × 512 float32 linear power, layout and bin mapping of roamer/core/radar_geometry.h) from the
// terrain, the radar scene and the true IMU state at the dwell centre. Everything the maps show
// comes from the physics below; nothing else in the output depends on the truth.
//
// Geometry (ROAMER paper, "Radar Signal Processing", eq. v_d = −rᵀ v_R):
//   T_world_radar = T_world_imu · T_imu_radar
//   v_R = R_world_radarᵀ (v_world + R_world_imu (ω_imu × p_imu_radar))
//   every scatterer at its own bearing u (radar frame) appears at Doppler v_d = −uᵀ v_R
//   (a moving one at uᵀ(v_obj,R − v_R)), at range bin |p − p_R| / range_res.
// Effects (each documented with its parameters in common/sim/RADAR_MODEL.md): thermal noise with
// exponential power and a floor varying by pixel, range and time; ground clutter from the terrain
// inside each pixel's antenna pattern (constant-γ σ0(ψ), R^-n, exponential speckle, shadowing by
// crests); static objects with Swerling fluctuation; movers; range/Doppler window sidelobes;
// zero-range leakage and a zero-Doppler ridge; occasional interference streaks.
//
// Determinism: a beam is a pure function of (seed, beam_index, state, angles); beams may be
// requested in any order and from any number of threads (Synthesize is const and uses per-thread
// scratch memory only).
#include <cstdint>
#include <memory>
#include <vector>

#include "roamer/core/radar_geometry.h"
#include "roamer/core/status.h"
#include "roamer/core/vehicle.h"
#include "roamer/sim/radar_scene.h"
#include "roamer/sim/world.h"

namespace roamer::sim {

/// Where and when the n-th beam of the sweep is taken: dwell centre t = n · beam_period_s.
struct ScheduledBeam {
  uint64_t index = 0;          ///< beam number since the start of the drive
  double t_s = 0.0;            ///< dwell centre, seconds since the start of the drive
  int64_t stamp_ns = 0;        ///< t0_ns + t_s on the host clock [ns]
  double azimuth_rad = 0.0;    ///< beam centre azimuth, radar frame (RadarSweep::AzimuthOfBeam)
  double elevation_rad = 0.0;  ///< beam centre elevation, radar frame
};
ScheduledBeam ScheduleBeam(const RadarSweep& sweep, uint64_t beam_index, int64_t t0_ns);
/// Number of beams whose dwell centre lies in [0, duration_s].
uint64_t BeamCount(const RadarSweep& sweep, double duration_s);

/// The radar's pose and velocity from the IMU's true state.
struct RadarKinematics {
  Pose3 T_world_radar;           ///< radar frame in world
  Vec3 v_radar_mps = Vec3::Zero();  ///< radar velocity in the radar frame, v_R [m/s]
};
RadarKinematics RadarMotion(const TruthState& imu_state, const Pose3& T_imu_radar);

class BeamSynthesizer {
 public:
  /// The terrain must outlive the synthesizer and answer const queries from several threads; the
  /// scene is copied. Heights and reflectivity are cached on a terrain_grid_step_m grid over the
  /// scene's box grown by (max range + 10 m − object_corridor_m), i.e. what the radar can reach
  /// from the route of a generated scene, so the per-beam cost does not depend on how expensive
  /// the terrain model is (outside the grid the terrain is queried directly: correct, slower).
  /// Building the grid costs one Height() and one Reflectivity() per node, on all cores.
  BeamSynthesizer(const VehicleParams& vehicle, const RadarSimParams& params,
                  const TerrainModel& terrain, const RadarScene& scene, uint64_t seed);
  ~BeamSynthesizer();
  BeamSynthesizer(const BeamSynthesizer&) = delete;
  BeamSynthesizer& operator=(const BeamSynthesizer&) = delete;

  /// Ok, or why the parameters were refused (then Synthesize returns an empty beam).
  const Status& status() const;

  /// Fills *out (resized to n_pixels × n_range × n_doppler) with the beam whose dwell centre has
  /// the IMU state `imu_state_at_dwell_centre`. Thread-safe; identical bytes for identical inputs.
  /// A non-finite state or angle (or refused params) gives an empty beam (n_pixels = 0).
  void Synthesize(const TruthState& imu_state_at_dwell_centre, uint64_t beam_index,
                  double beam_az_rad, double beam_el_rad, int64_t stamp_ns, RadarBeam* out) const;

  /// Mean noise floor of one pixel at time t_s (what the thermal noise is scaled by) [linear].
  double NoiseFloor(int pixel, double t_s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roamer::sim
