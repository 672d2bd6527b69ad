#pragma once
// YAML ↔ roamer::sim::RadarSimParams (the physical radar model of the simulator; see
// common/sim/RADAR_MODEL.md). Every key is optional and keeps the in-class default; unknown keys
// are an error (LoadRadarSimFile/String call Finish). Layout:
//
//   effects: {noise: true, clutter: true, speckle: true, objects: true, movers: true,
//             window_sidelobes: true, antenna_sidelobes: true, leakage: true, interference: true}
//   noise: {floor_power: 1.0, pixel_sigma_db: 1.5, temporal_amp_db: 1.0, temporal_period_s: 11,
//           range_tilt_db: 1.0}
//   clutter: {snr_1m2_at_10m_db: 61, range_exponent: 4, gamma_db: -15, critical_grazing_deg: 1.5,
//             ground_range_step_m: 0.3, ground_azimuth_step_deg: 0.125, ...}
//   antenna: {beamwidth_scale: 1.0, az_sidelobe_db: -27, el_sidelobe_db: -24}
//   objects: {corridor_m: 80, trail_clear_half_width_m: 2.5, post_spacing_m: 45,
//             rock: {density_per_m2: 0.004, rcs_median_dbsm: -6, rcs_sigma_db: 5, height_m: 0.25,
//                    radius_m: 0.3, swerling: 3}, bush: {...}, tree: {...}, post: {...}}
//   movers: {per_minute: 1.0, time_horizon_s: 180, speed_min_mps: 1, speed_max_mps: 9,
//            rcs_median_dbsm: 3, lifetime_s: 20}
//   windows: {range: hann, range_sll_db: -35, doppler: taylor, doppler_sll_db: -38,
//             sidelobe_extent_bins: 24, sidelobe_apply_rel_noise: 0.1}
//   leakage: {zero_range_db: 45, range_decay_db_per_bin: 7, band_db: 12, doppler_skirt_bins: 4,
//             zero_doppler_ridge_db: 10, zero_doppler_ridge_decay_db_per_bin: 0.03}
//   interference: {probability: 0.03, inr_min_db: 4, inr_max_db: 15, pixel_probability: 0.5}
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/sim/radar_scene.h"

namespace roamer::config {

/// Fills the Params from a reader rooted at the radar-sim map (does not Finish, so the map can
/// sit inside a larger file). Throws ConfigError naming the file and key, also when Validate fails.
sim::RadarSimParams LoadRadarSim(const ParamReader& r);
/// Loads, validates and Finish()es a whole file of these keys.
sim::RadarSimParams LoadRadarSimFile(const std::string& path);
sim::RadarSimParams LoadRadarSimString(const std::string& yaml, const std::string& origin);
/// Writes every value in the layout above (LoadRadarSimString(RadarSimToYaml(p)) == p).
std::string RadarSimToYaml(const sim::RadarSimParams& p);

}  // namespace roamer::config
