#include "roamer/sim/param_tables.h"

#include <cerrno>
#include <cstdlib>

namespace roamer::sim {

const ParamTable<TerrainParams>& TerrainParamTable() {
  using P = TerrainParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, hill_amplitude_m, "hill_amplitude_m", "m", Range::Closed(0, 100), "amplitude of each hill component (bound: 100 m)"),
      ROAMER_PARAM(P, hill_wavelength_min_m, "hill_wavelength_min_m", "m", Range::OpenClosed(0, 1e4), "shortest hill wavelength (<= max)"),
      ROAMER_PARAM(P, hill_wavelength_max_m, "hill_wavelength_max_m", "m", Range::OpenClosed(0, 1e4), "longest hill wavelength"),
      ROAMER_PARAM(P, hill_components, "hill_components", "", Range::Closed(0, 64), "number of hill sinusoids"),
      ROAMER_PARAM(P, roughness, "roughness", "", Range::Closed(0, 10), "scale of the trail bumps (0: smooth ground)"),
      ROAMER_PARAM(P, bump_amplitude_1m_m, "bump_amplitude_1m_m", "m", Range::ClosedOpen(0, 0.2), "bump amplitude at 1 m wavelength"),
      ROAMER_PARAM(P, bump_spectrum_exponent, "bump_spectrum_exponent", "", Range::Closed(-3, 3), "A ∝ λ^exponent"),
      ROAMER_PARAM(P, bump_wavelength_min_m, "bump_wavelength_min_m", "m", Range::Closed(0.2, 1e3), "shortest bump wavelength (>= 0.2 m: shorter bumps alias on the 400 Hz truth grid)"),
      ROAMER_PARAM(P, bump_wavelength_max_m, "bump_wavelength_max_m", "m", Range::Closed(0.2, 1e3), "longest bump wavelength (>= min)"),
      ROAMER_PARAM(P, bump_components, "bump_components", "", Range::Closed(0, 256), "number of bump sinusoids"),
      ROAMER_PARAM(P, patch_wavelength_m, "patch_wavelength_m", "m", Range::OpenClosed(1, 1e5), "scale of the roughness patchiness"),
      ROAMER_PARAM(P, patch_depth, "patch_depth", "", Range::Closed(0, 1), "patchiness: bump gain in [1−depth, 1+depth]"),
  };
  return t;
}

const ParamTable<DynamicsParams>& DynamicsParamTable() {
  using P = DynamicsParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, wheelbase_m, "wheelbase_m", "m", Range::Open(0.5, 10), "front–rear axle distance"),
      ROAMER_PARAM(P, track_m, "track_m", "m", Range::Open(0.5, 5), "left–right wheel distance"),
      ROAMER_PARAM(P, imu_height_m, "imu_height_m", "m", Range::Open(0, 5), "static IMU height above the ground plane"),
      ROAMER_PARAM(P, heave_hz, "heave_hz", "Hz", Range::Open(0.2, 20), "suspension heave natural frequency"),
      ROAMER_PARAM(P, pitch_hz, "pitch_hz", "Hz", Range::Open(0.2, 20), "suspension pitch natural frequency"),
      ROAMER_PARAM(P, roll_hz, "roll_hz", "Hz", Range::Open(0.2, 20), "suspension roll natural frequency"),
      ROAMER_PARAM(P, damping_ratio, "damping_ratio", "", Range::OpenClosed(0.05, 2), "suspension damping ratio"),
      ROAMER_PARAM(P, roll_per_lat_accel, "roll_per_lat_accel", "rad/(m/s²)", Range::Open(-0.1, 0.1), "body roll outwards per lateral accel"),
      ROAMER_PARAM(P, pitch_per_long_accel, "pitch_per_long_accel", "rad/(m/s²)", Range::Open(-0.1, 0.1), "squat/dive per longitudinal accel"),
      ROAMER_PARAM(P, sideslip_per_lat_accel, "sideslip_per_lat_accel", "rad/(m/s²)", Range::Open(-0.1, 0.1), "body yaw minus course per lateral accel"),
      ROAMER_PARAM(P, max_lat_accel_mps2, "max_lat_accel_mps2", "m/s²", Range::Open(0.5, 15), "lateral acceleration limit on dirt"),
      ROAMER_PARAM(P, max_accel_mps2, "max_accel_mps2", "m/s²", Range::Open(0.1, 15), "longitudinal acceleration limit"),
      ROAMER_PARAM(P, max_decel_mps2, "max_decel_mps2", "m/s²", Range::Open(0.1, 15), "braking limit"),
      ROAMER_PARAM(P, path_smoothing_m, "path_smoothing_m", "m", Range::Closed(0, 50), "Gaussian smoothing of the waypoint curve"),
      ROAMER_PARAM(P, speed_smoothing_s, "speed_smoothing_s", "s", Range::Closed(0.1, 5), "raised-cosine smoothing of the speed profile"),
  };
  return t;
}

const ParamTable<ImuSimParams>& ImuSimParamTable() {
  using P = ImuSimParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, clock_offset_s, "clock_offset_s", "s", Range::ClosedOpen(0, 400000.0), "sensor SampleTime clock reading at drive start (u32 ticks of 100 us)"),
      ROAMER_PARAM(P, clock_drift_ppm, "clock_drift_ppm", "ppm", Range::Closed(-1000, 1000), "sensor clock rate error vs host (+ = fast)"),
      ROAMER_PARAM(P, sensor_latency_s, "sensor_latency_s", "s", Range::ClosedOpen(0, 0.1), "sample instant → first CAN frame start"),
      ROAMER_PARAM(P, bus_bitrate_bps, "bus_bitrate_bps", "bit/s", Range::Closed(1e4, 8000000.0), "CAN bit rate"),
      ROAMER_PARAM(P, rx_jitter_mean_s, "rx_jitter_mean_s", "s", Range::ClosedOpen(0, 0.01), "exponential host receive jitter, mean"),
      ROAMER_PARAM(P, rx_spike_probability, "rx_spike_probability", "", Range::Closed(0, 0.1), "per sample probability of a receive delay spike"),
      ROAMER_PARAM(P, rx_spike_mean_s, "rx_spike_mean_s", "s", Range::ClosedOpen(0, 0.1), "exponential mean of a spike"),
      ROAMER_PARAM(P, turn_on_bias_scale, "turn_on_bias_scale", "", Range::Closed(0, 100), "initial bias σ as multiple of bias stability"),
      ROAMER_PARAM(P, engine_idle_hz, "engine_idle_hz", "Hz", Range::Open(0, 150), "engine vibration fundamental at idle"),
      ROAMER_PARAM(P, engine_hz_per_mps, "engine_hz_per_mps", "Hz/(m/s)", Range::ClosedOpen(0, 10), "fundamental increase per m/s of speed"),
      ROAMER_PARAM(P, engine_accel_idle_mps2, "engine_accel_idle_mps2", "m/s²", Range::ClosedOpen(0, 50), "engine vibration amplitude at idle, per axis"),
      ROAMER_PARAM(P, engine_accel_per_mps, "engine_accel_per_mps", "m/s² / (m/s)", Range::ClosedOpen(0, 50), "amplitude increase per m/s of speed"),
      ROAMER_PARAM(P, engine_gyro_per_accel, "engine_gyro_per_accel", "(rad/s)/(m/s²)", Range::ClosedOpen(0, 50), "gyro vibration per accel vibration"),
      ROAMER_PARAM(P, shock_rate_per_m, "shock_rate_per_m", "1/m", Range::ClosedOpen(0, 50), "terrain shocks per metre at roughness 1"),
      ROAMER_PARAM(P, shock_accel_mps2, "shock_accel_mps2", "m/s²", Range::ClosedOpen(0, 50), "mean shock peak at 10 m/s, roughness 1"),
      ROAMER_PARAM(P, shock_gyro_per_accel, "shock_gyro_per_accel", "(rad/s)/(m/s²)", Range::ClosedOpen(0, 50), "gyro shock per accel shock"),
      ROAMER_PARAM(P, shock_freq_min_hz, "shock_freq_min_hz", "Hz", Range::Open(0, 200), "structural ringing frequency range; lowest structural ringing frequency (<= max)"),
      ROAMER_PARAM(P, shock_freq_max_hz, "shock_freq_max_hz", "Hz", Range::Open(0, 200), "highest ringing frequency (below Nyquist of 400 Hz)"),
      ROAMER_PARAM(P, shock_decay_s, "shock_decay_s", "s", Range::Open(0.001, 1), "ringing decay time constant"),
      ROAMER_PARAM(P, status_word, "status_word", "", Range::Any(), "StatusWord sent (selftest + filter valid bits)"),
  };
  return t;
}

const ParamTable<LidarOdometryParams>& LidarOdometryParamTable() {
  using P = LidarOdometryParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, first_sample_s, "first_sample_s", "s", Range::ClosedOpen(0, 1), "first scan time after drive start"),
      ROAMER_PARAM(P, jitter_rot_rad, "jitter_rot_rad", "rad", Range::ClosedOpen(0, 10), "per-pose rotation jitter σ per axis"),
      ROAMER_PARAM(P, jitter_trans_m, "jitter_trans_m", "m", Range::ClosedOpen(0, 10), "per-pose translation jitter σ per axis"),
      ROAMER_PARAM(P, step_trans_noise_frac, "step_trans_noise_frac", "", Range::ClosedOpen(0, 10), "accumulating σ per axis ∝ step length"),
      ROAMER_PARAM(P, rot_walk_rad_per_sqrt_m, "rot_walk_rad_per_sqrt_m", "rad/√m", Range::ClosedOpen(0, 10), "accumulating rotation random walk"),
      ROAMER_PARAM(P, scale_error_sigma, "scale_error_sigma", "", Range::ClosedOpen(0, 10), "initial translation scale error σ"),
      ROAMER_PARAM(P, scale_walk_per_sqrt_m, "scale_walk_per_sqrt_m", "1/√m", Range::ClosedOpen(0, 10), "scale error random walk"),
      ROAMER_PARAM(P, yaw_drift_sigma_rad_per_m, "yaw_drift_sigma_rad_per_m", "rad/m", Range::ClosedOpen(0, 10), "yaw drift rate σ per distance"),
      ROAMER_PARAM(P, yaw_drift_walk_rad_per_m_sqrt_m, "yaw_drift_walk_rad_per_m_sqrt_m", "rad/m/√m", Range::ClosedOpen(0, 10), "random walk of that rate"),
      ROAMER_PARAM(P, z_drift_sigma, "z_drift_sigma", "m/m", Range::ClosedOpen(0, 10), "vertical drift per distance σ"),
      ROAMER_PARAM(P, tilt_walk_rad_per_sqrt_s, "tilt_walk_rad_per_sqrt_s", "rad/√s", Range::ClosedOpen(0, 10), "roll/pitch output error random walk"),
      ROAMER_PARAM(P, tilt_bound_rad, "tilt_bound_rad", "rad", Range::ClosedOpen(0, 10), "roll/pitch error is clamped (gravity-bounded)"),
      ROAMER_PARAM(P, outlier_rate_per_s, "outlier_rate_per_s", "1/s", Range::ClosedOpen(0, 10), "rare registration failures"),
      ROAMER_PARAM(P, outlier_trans_m, "outlier_trans_m", "m", Range::ClosedOpen(0, 10), "σ of the jump per axis (persists)"),
      ROAMER_PARAM(P, outlier_rot_rad, "outlier_rot_rad", "rad", Range::ClosedOpen(0, 10), "σ of the rotation jump per axis"),
      ROAMER_PARAM(P, latency_mean_s, "latency_mean_s", "s", Range::ClosedOpen(0, 1), "output latency, mean (publish = sample + latency)"),
      ROAMER_PARAM(P, latency_jitter_s, "latency_jitter_s", "s", Range::Closed(0, 1), "output latency uniform jitter half-width (<= latency_mean_s: latency never negative)"),
  };
  return t;
}

const ParamTable<ObjectKindParams>& ObjectKindParamTable() {
  using P = ObjectKindParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, density_per_m2, "density_per_m2", "1/m^2", Range::Closed(0, 1), "mean number per m² of ground inside the corridor"),
      ROAMER_PARAM(P, rcs_median_dbsm, "rcs_median_dbsm", "dBsm", Range::Closed(-60, 60), "median RCS"),
      ROAMER_PARAM(P, rcs_sigma_db, "rcs_sigma_db", "dB", Range::Closed(0, 20), "log-normal spread of the RCS between objects"),
      ROAMER_PARAM(P, height_m, "height_m", "m", Range::Closed(0, 30), "height of the scattering centre above ground"),
      ROAMER_PARAM(P, radius_m, "radius_m", "m", Range::Closed(0, 10), "physical radius (spreads the return over range bins)"),
      ROAMER_PARAM(P, swerling, "swerling", "", Range::Closed(0, 3), "beam-to-beam fluctuation: 0 steady, 1 exponential (many scatterers), 3 chi-square 4 dof (one dominant)"),
  };
  return t;
}


const ParamTable<ScenarioParams>& ScenarioParamTable() {
  using P = ScenarioParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM_REQUIRED(P, name, "name", "", Range::Any(), "short name (letters, digits, _ and -): it names dataset folders"),
        ROAMER_PARAM(P, description, "description", "", Range::Any(), "one line of prose"),
        ROAMER_PARAM_CODEC(P, t0_ns, "t0_s", "s", "host epoch of the drive start (whole seconds)", EpochSecondsCodec),
        ROAMER_PARAM(P, initial_rest_s, "initial_rest_s", "s", Range::Closed(0, 60), "standstill before the drive starts"),
        ROAMER_PARAM(P, final_rest_s, "final_rest_s", "s", Range::Closed(0, 60), "standstill after arriving"),
    };
    AppendNested(&rows, TerrainParamTable(), "terrain.", "terrain.", [](P& p) -> TerrainParams& { return p.terrain; });
    AppendNested(&rows, DynamicsParamTable(), "dynamics.", "dynamics.", [](P& p) -> DynamicsParams& { return p.dynamics; });
    AppendNested(&rows, ImuSimParamTable(), "imu.", "imu.", [](P& p) -> ImuSimParams& { return p.imu; });
    AppendNested(&rows, LidarOdometryParamTable(), "lidar.", "lidar.", [](P& p) -> LidarOdometryParams& { return p.lidar; });
    return rows;
  }();
  return t;
}

const ParamTable<RadarSimParams>& RadarSimParamTable() {
  using P = RadarSimParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
      ROAMER_PARAM(P, noise_enabled, "effects.noise", "", Range::Any(), "thermal noise (exponential power)"),
      ROAMER_PARAM(P, clutter_enabled, "effects.clutter", "", Range::Any(), "ground clutter from the terrain"),
      ROAMER_PARAM(P, speckle_enabled, "effects.speckle", "", Range::Any(), "exponential speckle of clutter cells"),
      ROAMER_PARAM(P, objects_enabled, "effects.objects", "", Range::Any(), "static reflectors of the scene"),
      ROAMER_PARAM(P, movers_enabled, "effects.movers", "", Range::Any(), "moving reflectors of the scene"),
      ROAMER_PARAM(P, window_sidelobes_enabled, "effects.window_sidelobes", "", Range::Any(), "range/Doppler window response around returns"),
      ROAMER_PARAM(P, antenna_sidelobes_enabled, "effects.antenna_sidelobes", "", Range::Any(), "pixel pattern sidelobes beyond the main lobe"),
      ROAMER_PARAM(P, leakage_enabled, "effects.leakage", "", Range::Any(), "zero-range band and zero-Doppler ridge"),
      ROAMER_PARAM(P, interference_enabled, "effects.interference", "", Range::Any(), "occasional raised rows/columns"),
      ROAMER_PARAM(P, noise_floor_power, "noise.floor_power", "", Range::OpenClosed(0, 1e6), "mean noise power per cell, nominal"),
      ROAMER_PARAM(P, noise_pixel_sigma_db, "noise.pixel_sigma_db", "dB", Range::Closed(0, 10), "spread of the fixed per-pixel floor offset"),
      ROAMER_PARAM(P, noise_temporal_amp_db, "noise.temporal_amp_db", "dB", Range::Closed(0, 10), "amplitude of the slow floor variation"),
      ROAMER_PARAM(P, noise_temporal_period_s, "noise.temporal_period_s", "s", Range::OpenClosed(0, 1e4), "main period of the slow variation"),
      ROAMER_PARAM(P, noise_range_tilt_db, "noise.range_tilt_db", "dB", Range::Closed(0, 60), "floor rise towards range bin 0 (1/f noise)"),
      ROAMER_PARAM(P, snr_1m2_at_10m_db, "clutter.snr_1m2_at_10m_db", "dB", Range::Closed(-100, 200), "SNR of a 1 m^2 target at 10 m, boresight"),
      ROAMER_PARAM(P, range_exponent, "clutter.range_exponent", "", Range::Closed(2, 6), "two-way spreading loss exponent (R^-n)"),
      ROAMER_PARAM(P, clutter_gamma_db, "clutter.gamma_db", "dB", Range::Closed(-100, 10), "constant-γ model σ0 = γ sin ψ"),
      ROAMER_PARAM(P, clutter_critical_grazing_deg, "clutter.critical_grazing_deg", "deg", Range::ClosedOpen(0, 45), "below this grazing angle clutter falls off (rough surface)"),
      ROAMER_PARAM(P, ground_range_step_m, "clutter.ground_range_step_m", "m", Range::OpenClosed(0.01, 1), "ground sample spacing along each azimuth line"),
      ROAMER_PARAM(P, ground_azimuth_step_deg, "clutter.ground_azimuth_step_deg", "deg", Range::OpenClosed(0.005, 1), "azimuth line spacing inside the main fan"),
      ROAMER_PARAM(P, ground_main_fan_half_deg, "clutter.ground_main_fan_half_deg", "deg", Range::Closed(2, 30), "half width of the main fan around the beam"),
      ROAMER_PARAM(P, ground_far_azimuth_step_deg, "clutter.ground_far_azimuth_step_deg", "deg", Range::OpenClosed(0.05, 10), "line spacing in the sidelobe fan"),
      ROAMER_PARAM(P, ground_far_fan_half_deg, "clutter.ground_far_fan_half_deg", "deg", Range::Closed(2, 90), "half width of the sidelobe fan"),
      ROAMER_PARAM(P, ground_min_range_m, "clutter.ground_min_range_m", "m", Range::ClosedOpen(0, 20), "nearest ground sampled (bumper/hood shadow)"),
      ROAMER_PARAM(P, min_contribution_rel_noise, "clutter.min_contribution_rel_noise", "", Range::Closed(0, 1e3), "contributions weaker than this fraction of the noise floor are skipped"),
      ROAMER_PARAM(P, terrain_grid_step_m, "clutter.terrain_grid_step_m", "m", Range::Closed(0.05, 5), "cached height grid spacing"),
      ROAMER_PARAM(P, antenna_beamwidth_scale, "antenna.beamwidth_scale", "", Range::Closed(0.25, 4), "two-way −3 dB width = scale × pixel extent"),
      ROAMER_PARAM(P, antenna_az_sidelobe_db, "antenna.az_sidelobe_db", "dB", Range::Open(-100, 0), "azimuth sidelobe plateau (two-way)"),
      ROAMER_PARAM(P, antenna_el_sidelobe_db, "antenna.el_sidelobe_db", "dB", Range::Open(-100, 0), "elevation sidelobe plateau (two-way)"),
      ROAMER_PARAM(P, object_corridor_m, "objects.corridor_m", "m", Range::OpenClosed(0, 1e4), "objects lie within this distance of the route"),
      ROAMER_PARAM(P, trail_clear_half_width_m, "objects.trail_clear_half_width_m", "m", Range::Closed(0, 1e4), "and no closer than this (the trail itself)"),
      ROAMER_PARAM(P, post_spacing_m, "objects.post_spacing_m", "m", Range::Closed(0, 1e4), "marker posts along the trail edge (0 = none)"),
      ROAMER_PARAM(P, movers_per_minute, "movers.per_minute", "1/min", Range::Closed(0, 1e3), "mean rate of moving objects over the horizon"),
      ROAMER_PARAM(P, mover_time_horizon_s, "movers.time_horizon_s", "s", Range::OpenClosed(0, 1e5), "movers are placed in [0, horizon]"),
      ROAMER_PARAM(P, mover_speed_min_mps, "movers.speed_min_mps", "m/s", Range::ClosedOpen(0, 40), "lowest own speed of a mover"),
      ROAMER_PARAM(P, mover_speed_max_mps, "movers.speed_max_mps", "m/s", Range::ClosedOpen(0, 40), "highest own speed of a mover (>= min)"),
      ROAMER_PARAM(P, mover_rcs_median_dbsm, "movers.rcs_median_dbsm", "dBsm", Range::Closed(-60, 60), "median RCS (log-normal, 4 dB)"),
      ROAMER_PARAM(P, mover_lifetime_s, "movers.lifetime_s", "s", Range::OpenClosed(0, 1e5), "how long each one moves"),
      ROAMER_PARAM(P, range_window, "windows.range", "", Range::Any(), "range window function"),
      ROAMER_PARAM(P, range_window_sll_db, "windows.range_sll_db", "dB", Range::Closed(-80, -13), "Taylor sidelobe level if Taylor"),
      ROAMER_PARAM(P, doppler_window, "windows.doppler", "", Range::Any(), "Doppler window function"),
      ROAMER_PARAM(P, doppler_window_sll_db, "windows.doppler_sll_db", "dB", Range::Closed(-80, -13), "Taylor sidelobe level if Taylor"),
      ROAMER_PARAM(P, sidelobe_extent_bins, "windows.sidelobe_extent_bins", "", Range::Closed(2, 128), "sidelobes written out to ± this many bins"),
      ROAMER_PARAM(P, sidelobe_apply_rel_noise, "windows.sidelobe_apply_rel_noise", "", Range::Closed(0, 1e3), "window sidelobes are written only for returns above this fraction of the floor"),
      ROAMER_PARAM(P, leakage_zero_range_db, "leakage.zero_range_db", "dB", Range::Closed(-100, 200), "TX→RX leakage at range bin 0, zero Doppler, re floor"),
      ROAMER_PARAM(P, leakage_range_decay_db_per_bin, "leakage.range_decay_db_per_bin", "dB/bin", Range::Closed(0, 200), "its fall-off with range bin"),
      ROAMER_PARAM(P, leakage_band_db, "leakage.band_db", "dB", Range::Closed(-100, 200), "phase-noise band across all Doppler at bin 0"),
      ROAMER_PARAM(P, leakage_doppler_skirt_bins, "leakage.doppler_skirt_bins", "bins", Range::Closed(0, 1e3), "half width of the zero-Doppler skirt"),
      ROAMER_PARAM(P, zero_doppler_ridge_db, "leakage.zero_doppler_ridge_db", "dB", Range::Closed(-100, 200), "ridge at the zero-Doppler column, re floor"),
      ROAMER_PARAM(P, zero_doppler_ridge_decay_db_per_bin, "leakage.zero_doppler_ridge_decay_db_per_bin", "dB/bin", Range::Closed(0, 200), "ridge fall-off with range"),
      ROAMER_PARAM(P, interference_probability, "interference.probability", "", Range::Closed(0, 1), "chance per beam of one interference streak"),
      ROAMER_PARAM(P, interference_inr_min_db, "interference.inr_min_db", "dB", Range::Closed(-100, 200), "streak power re floor, uniform in [min, max]"),
      ROAMER_PARAM(P, interference_inr_max_db, "interference.inr_max_db", "dB", Range::Closed(-100, 200), "highest streak power re floor"),
      ROAMER_PARAM(P, interference_pixel_probability, "interference.pixel_probability", "", Range::Closed(0, 1), "each pixel of the beam hit with this chance"),
    };
    AppendNested(&rows, ObjectKindParamTable(), "objects.rock.", "rock.", [](P& p) -> ObjectKindParams& { return p.rock; });
    AppendNested(&rows, ObjectKindParamTable(), "objects.bush.", "bush.", [](P& p) -> ObjectKindParams& { return p.bush; });
    AppendNested(&rows, ObjectKindParamTable(), "objects.tree.", "tree.", [](P& p) -> ObjectKindParams& { return p.tree; });
    AppendNested(&rows, ObjectKindParamTable(), "objects.post.", "post.", [](P& p) -> ObjectKindParams& { return p.post; });
    return rows;
  }();
  return t;
}

std::string EpochSecondsCodec::Format(int64_t t_ns) { return std::to_string(t_ns / 1'000'000'000LL); }

bool EpochSecondsCodec::Parse(const std::string& text, int64_t* t_ns) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long s = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || s <= 0 || s > 4'000'000'000LL) return false;
  *t_ns = static_cast<int64_t>(s) * 1'000'000'000LL;
  return true;
}

}  // namespace roamer::sim
