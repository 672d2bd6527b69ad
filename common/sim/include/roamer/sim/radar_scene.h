#pragma once
// The radar's world: the parameters of the physical radar model (RadarSimParams) and the discrete
// objects scattered along the route (RadarScene). The beam synthesizer
// (radar_beam_synthesizer.h) turns a scene, the terrain and the true vehicle state into the
// range-Doppler maps of one EchoDrive beam. The model is documented in common/sim/RADAR_MODEL.md.
//
// Scene file format (little-endian, written by Write, checked by Read):
//   char[8]  magic "RDRSCN01"
//   uint32   format version (1)
//   uint32   header bytes that follow before the records (24)
//   uint64   seed the scene was generated with
//   double   corridor box x_min, y_min, x_max, y_max [m, world]   (32 bytes, counted below)
//   uint32   number of static reflectors S
//   uint32   number of moving reflectors M
//   S × {double x, y, z, rcs_m2, radius_m; uint8 kind; uint8 pad[7]}          (48 bytes each)
//   M × {double p0 x, y, z, v x, y, z, t_start_s, t_end_s, rcs_m2}           (72 bytes each)
//   uint64   FNV-1a 64 checksum of every byte above
// Read rejects a wrong magic/version, a size that does not match the counts (truncated or
// trailing bytes), a checksum mismatch, non-finite values and unknown kinds, each with a reason.
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"
#include "roamer/sim/world.h"

namespace roamer::sim {

/// Range or Doppler FFT window; its power response sets the sidelobes of every strong return.
enum class RadarWindow : uint8_t {
  kHann = 0,    ///< first sidelobe −31.5 dB, falloff 18 dB/octave
  kTaylor = 1,  ///< Taylor n̄ = 4 with the sidelobe level *_window_sll_db, falloff 6 dB/octave
};
const char* ToString(RadarWindow w);

/// Statistics of one kind of static object (log-normal RCS, Swerling fluctuation per beam).
struct ObjectKindParams {
  double density_per_m2 = 0.0;    ///< mean number per m² of ground inside the corridor
  double rcs_median_dbsm = 0.0;   ///< median RCS [dBsm]
  double rcs_sigma_db = 3.0;      ///< log-normal spread of the RCS between objects [dB]
  double height_m = 0.5;          ///< height of the scattering centre above ground [m]
  double radius_m = 0.3;          ///< physical radius (spreads the return over range bins) [m]
  /// Swerling case of the beam-to-beam fluctuation: 1 (exponential, many small scatterers:
  /// bushes, trees) or 3 (chi-square 4 dof, one dominant scatterer: rocks, posts), 0 = steady.
  int swerling = 1;
  Status Validate(const std::string& name) const;
};

struct RadarSimParams {
  // --- switches (tests turn effects off one by one; defaults are the full model) ---
  bool noise_enabled = true;              ///< thermal noise (exponential power)
  bool clutter_enabled = true;            ///< ground clutter from the terrain
  bool speckle_enabled = true;            ///< exponential speckle of clutter cells
  bool objects_enabled = true;            ///< static reflectors of the scene
  bool movers_enabled = true;             ///< moving reflectors of the scene
  bool window_sidelobes_enabled = true;   ///< range/Doppler window response around returns
  bool antenna_sidelobes_enabled = true;  ///< pixel pattern sidelobes beyond the main lobe
  bool leakage_enabled = true;            ///< zero-range band and zero-Doppler ridge
  bool interference_enabled = true;       ///< occasional raised rows/columns

  // --- thermal noise ---
  double noise_floor_power = 1.0;         ///< mean noise power per cell, nominal [linear]
  double noise_pixel_sigma_db = 1.5;      ///< spread of the fixed per-pixel floor offset [dB]
  double noise_temporal_amp_db = 1.0;     ///< amplitude of the slow floor variation [dB]
  double noise_temporal_period_s = 11.0;  ///< main period of the slow variation [s]
  double noise_range_tilt_db = 1.0;       ///< floor rise towards range bin 0 (1/f noise) [dB]

  // --- radar equation and ground clutter ---
  /// SNR of a 1 m² target at 10 m on a pixel's boresight [dB]; sets the overall scale.
  double snr_1m2_at_10m_db = 61.0;
  double range_exponent = 4.0;            ///< two-way spreading loss exponent (R^-n)
  double clutter_gamma_db = -15.0;        ///< constant-γ model σ0 = γ sin ψ [dB]
  /// Below this grazing angle σ0 falls off further as (ψ/ψc)² (micro-shadowing) [deg].
  double clutter_critical_grazing_deg = 1.5;
  double ground_range_step_m = 0.3;      ///< ground sample spacing along each azimuth line [m]
  double ground_azimuth_step_deg = 0.125;   ///< azimuth line spacing inside the main fan [deg]
  double ground_main_fan_half_deg = 4.0;  ///< half width of the main fan around the beam [deg]
  double ground_far_azimuth_step_deg = 1.0;  ///< line spacing in the sidelobe fan [deg]
  double ground_far_fan_half_deg = 70.0;     ///< half width of the sidelobe fan [deg]
  double ground_min_range_m = 0.8;        ///< nearest ground sampled (bumper/hood shadow) [m]
  /// Contributions weaker than this fraction of the noise floor are dropped (speed).
  double min_contribution_rel_noise = 0.02;
  double terrain_grid_step_m = 0.5;       ///< cached height grid spacing [m]

  // --- antenna (two-way power pattern of one pixel, separable in az and el) ---
  double antenna_beamwidth_scale = 1.0;   ///< two-way −3 dB width = scale × pixel extent
  double antenna_az_sidelobe_db = -27.0;  ///< azimuth sidelobe plateau (two-way) [dB]
  double antenna_el_sidelobe_db = -24.0;  ///< elevation sidelobe plateau (two-way) [dB]

  // --- static objects (scene generation) ---
  double object_corridor_m = 80.0;        ///< objects lie within this distance of the route [m]
  double trail_clear_half_width_m = 2.5;  ///< and no closer than this (the trail itself) [m]
  ObjectKindParams rock{0.004, -6.0, 5.0, 0.25, 0.3, 3};
  ObjectKindParams bush{0.008, -4.0, 4.0, 0.5, 0.6, 1};
  ObjectKindParams tree{0.0015, 5.0, 4.0, 1.5, 0.25, 1};
  ObjectKindParams post{0.0, 0.0, 2.0, 0.6, 0.05, 3};
  double post_spacing_m = 45.0;           ///< marker posts along the trail edge (0 = none) [m]

  // --- moving objects (scene generation) ---
  double movers_per_minute = 1.0;         ///< mean rate of moving objects over the horizon
  double mover_time_horizon_s = 180.0;    ///< movers are placed in [0, horizon] [s]
  double mover_speed_min_mps = 1.0;       ///< their own speed range [m/s]
  double mover_speed_max_mps = 9.0;
  double mover_rcs_median_dbsm = 3.0;     ///< median RCS (log-normal, 4 dB) [dBsm]
  double mover_lifetime_s = 20.0;         ///< how long each one moves [s]

  // --- range/Doppler processing windows ---
  RadarWindow range_window = RadarWindow::kHann;
  double range_window_sll_db = -35.0;     ///< Taylor sidelobe level if Taylor [dB]
  RadarWindow doppler_window = RadarWindow::kTaylor;
  double doppler_window_sll_db = -38.0;
  int sidelobe_extent_bins = 24;          ///< sidelobes written out to ± this many bins
  /// A cell gets sidelobe arms when its first sidelobe would exceed this fraction of the floor.
  double sidelobe_apply_rel_noise = 0.1;

  // --- leakage ---
  double leakage_zero_range_db = 45.0;    ///< TX→RX leakage at range bin 0, zero Doppler, re floor
  double leakage_range_decay_db_per_bin = 7.0;  ///< its fall-off with range bin [dB/bin]
  double leakage_band_db = 12.0;          ///< phase-noise band across all Doppler at bin 0 [dB]
  double leakage_doppler_skirt_bins = 4.0;  ///< half width of the zero-Doppler skirt [bins]
  double zero_doppler_ridge_db = 10.0;     ///< ridge at the zero-Doppler column, re floor [dB]
  double zero_doppler_ridge_decay_db_per_bin = 0.03;  ///< ridge fall-off with range [dB/bin]

  // --- interference ---
  double interference_probability = 0.03; ///< chance per beam of one interference streak
  double interference_inr_min_db = 4.0;   ///< streak power re floor, uniform in [min, max] [dB]
  double interference_inr_max_db = 15.0;
  double interference_pixel_probability = 0.5;  ///< each pixel of the beam hit with this chance

  Status Validate() const;
};

/// The discrete objects along one route: deterministic from (terrain, route, params, seed).
class RadarScene {
 public:
  RadarScene() = default;
  /// Scatters rocks, bushes, trees and posts within params.object_corridor_m of the route
  /// (but not on the trail) and movers near it. route_polyline_world: ~1 m spaced xyz points.
  static RadarScene Generate(const TerrainModel& terrain,
                             const std::vector<Vec3>& route_polyline_world,
                             const RadarSimParams& params, uint64_t seed);
  /// Builds a scene from given objects (tests, or a scene from elsewhere).
  static RadarScene FromObjects(std::vector<StaticReflector> reflectors,
                                std::vector<MovingReflector> movers, double x_min_m,
                                double y_min_m, double x_max_m, double y_max_m, uint64_t seed);

  Status Write(const std::string& path) const;
  static Result<RadarScene> Read(const std::string& path);
  /// The same bytes Write puts in a file.
  std::string Serialize() const;
  static Result<RadarScene> Deserialize(const std::string& bytes, const std::string& origin);

  const std::vector<StaticReflector>& reflectors() const { return reflectors_; }
  const std::vector<MovingReflector>& movers() const { return movers_; }
  uint64_t seed() const { return seed_; }
  /// Box around the route's corridor [m, world]; the synthesizer caches terrain over it.
  double x_min_m() const { return x_min_; }
  double y_min_m() const { return y_min_; }
  double x_max_m() const { return x_max_; }
  double y_max_m() const { return y_max_; }
  bool operator==(const RadarScene& o) const;

 private:
  std::vector<StaticReflector> reflectors_;
  std::vector<MovingReflector> movers_;
  uint64_t seed_ = 0;
  double x_min_ = 0.0, y_min_ = 0.0, x_max_ = 0.0, y_max_ = 0.0;
};

}  // namespace roamer::sim
