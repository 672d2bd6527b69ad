#pragma once
// ScenarioParams: everything that defines one simulated drive except the vehicle file and the seed.
// Loaded from config/scenarios/*.yaml by roamer::config::LoadScenarioFile (common/config); the
// simulator core never parses files.
//
// World frame W: x east, y north, z up, gravity (0, 0, −g) with g from vehicle.yaml; no earth
// rotation, no Coriolis (a flat, non-rotating local frame: the truth is exactly what an ideal IMU
// integrates). Route coordinates are world x/y; heights come from the terrain.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"
#include "roamer/sim/calibration_error.h"

namespace roamer::sim {

/// One route point. The path is a smooth curve through the waypoints in order; the target speed
/// is interpolated linearly in arc length between waypoints and capped by the lateral-acceleration
/// limit of the path curvature.
struct RouteWaypoint {
  std::string name;        ///< label from the scenario file (for messages only)
  double x_m = 0.0;        ///< world east [m]
  double y_m = 0.0;        ///< world north [m]
  double speed_mps = 0.0;  ///< target speed when passing this waypoint [m/s]
  double stop_s = 0.0;     ///< standstill at this waypoint [s] (0: drive through)
};

/// A smooth elevation change of the terrain: h += −drop·σ(d/width), d the signed distance from
/// the line through (x, y) along the unit direction (dir_x, dir_y), σ(u) = (1 + tanh u)/2.
/// Models the drop from the upper trail loop to the lower path of the paper's drive.
struct ElevationStep {
  double x_m = 0.0;        ///< a point on the step's mid line [m]
  double y_m = 0.0;        ///< [m]
  double dir_x = 0.0;      ///< downhill direction (normalised by Validate's user) [-]
  double dir_y = -1.0;     ///< [-]
  double drop_m = 6.0;     ///< total height lost crossing the step [m]
  double width_m = 25.0;   ///< tanh length scale [m] (max slope drop/(2·width))
};

/// Procedural height field (deterministic from the seed): smooth hills, elevation steps and trail
/// bumps with random directions and phases whose amplitude follows a roughness spectrum
/// A(λ) = roughness · bump_amplitude_1m_m · λ^bump_spectrum_exponent, modulated by a smooth
/// patchiness field so some stretches are rougher than others.
struct TerrainParams {
  double hill_amplitude_m = 1.5;          ///< amplitude of each hill component [m]
  double hill_wavelength_min_m = 60.0;    ///< [m]
  double hill_wavelength_max_m = 300.0;   ///< [m]
  int hill_components = 6;                ///< number of hill sinusoids
  double roughness = 1.0;                 ///< scale of the trail bumps [-] (0 = smooth ground)
  double bump_amplitude_1m_m = 0.010;     ///< bump amplitude at 1 m wavelength [m]
  double bump_spectrum_exponent = 0.8;    ///< A ∝ λ^exponent [-]
  double bump_wavelength_min_m = 0.5;     ///< shortest bump wavelength [m]
  double bump_wavelength_max_m = 5.0;     ///< longest bump wavelength [m]
  int bump_components = 24;               ///< number of bump sinusoids
  double patch_wavelength_m = 80.0;       ///< scale of the roughness patchiness [m]
  double patch_depth = 0.6;               ///< patchiness: bump gain in [1−depth, 1+depth] [-]
  std::vector<ElevationStep> steps;       ///< elevation changes (upper loop → lower path)
  Status Validate() const;
};

/// Vehicle body and driving behaviour (Polaris RZR class): geometry, suspension, limits.
struct DynamicsParams {
  double wheelbase_m = 2.4;               ///< front–rear axle distance [m]
  double track_m = 1.6;                   ///< left–right wheel distance [m]
  double imu_height_m = 0.60;             ///< static IMU height above the ground plane [m]
  double heave_hz = 1.6;                  ///< suspension heave natural frequency [Hz]
  double pitch_hz = 1.9;                  ///< suspension pitch natural frequency [Hz]
  double roll_hz = 1.7;                   ///< suspension roll natural frequency [Hz]
  double damping_ratio = 0.35;            ///< suspension damping ratio [-]
  double roll_per_lat_accel = 0.008;      ///< body roll outwards per lateral accel [rad/(m/s²)]
  double pitch_per_long_accel = 0.006;    ///< squat/dive per longitudinal accel [rad/(m/s²)]
  double sideslip_per_lat_accel = 0.012;  ///< body yaw minus course per lateral accel [rad/(m/s²)]
  double max_lat_accel_mps2 = 4.5;        ///< lateral acceleration limit on dirt [m/s²]
  double max_accel_mps2 = 2.5;            ///< longitudinal acceleration limit [m/s²]
  double max_decel_mps2 = 3.5;            ///< braking limit [m/s²]
  double path_smoothing_m = 3.0;          ///< Gaussian smoothing of the waypoint curve [m]
  double speed_smoothing_s = 0.8;         ///< raised-cosine smoothing of the speed profile [s]
  Status Validate() const;
};

/// IMU clock, CAN bus timing and vibration (the datasheet noise is in vehicle.yaml).
struct ImuSimParams {
  double clock_offset_s = 1234.5678;       ///< sensor SampleTime clock reading at drive start [s]
  double clock_drift_ppm = 35.0;           ///< sensor clock rate error vs host (+ = fast) [ppm]
  double sensor_latency_s = 0.0010;        ///< sample instant → first CAN frame start [s]
  double bus_bitrate_bps = 1.0e6;          ///< CAN bit rate [bit/s]
  double rx_jitter_mean_s = 1.0e-4;        ///< exponential host receive jitter, mean [s]
  double rx_spike_probability = 0.002;     ///< per sample probability of a receive delay spike [-]
  double rx_spike_mean_s = 2.0e-3;         ///< exponential mean of a spike [s]
  double turn_on_bias_scale = 1.0;         ///< initial bias σ as multiple of bias stability [-]
  double engine_idle_hz = 30.0;            ///< engine vibration fundamental at idle [Hz]
  double engine_hz_per_mps = 2.5;          ///< fundamental increase per m/s of speed [Hz/(m/s)]
  double engine_accel_idle_mps2 = 0.04;    ///< engine vibration amplitude at idle, per axis [m/s²]
  double engine_accel_per_mps = 0.035;     ///< amplitude increase per m/s of speed [m/s² / (m/s)]
  double engine_gyro_per_accel = 0.012;    ///< gyro vibration per accel vibration [(rad/s)/(m/s²)]
  double shock_rate_per_m = 0.25;          ///< terrain shocks per metre at roughness 1 [1/m]
  double shock_accel_mps2 = 3.0;           ///< mean shock peak at 10 m/s, roughness 1 [m/s²]
  double shock_gyro_per_accel = 0.03;      ///< gyro shock per accel shock [(rad/s)/(m/s²)]
  double shock_freq_min_hz = 18.0;         ///< structural ringing frequency range [Hz]
  double shock_freq_max_hz = 45.0;         ///< [Hz]
  double shock_decay_s = 0.04;             ///< ringing decay time constant [s]
  uint32_t status_word = 0x00000003;       ///< StatusWord sent (selftest + filter valid bits)
  Status Validate() const;
};

/// A LiDAR-odometry degradation interval [t_start_s, t_end_s) (seconds since drive start).
struct LidarDegradation {
  enum class Kind : uint8_t {
    kUnderReport,  ///< translation increments scaled by `scale` (featureless stretch)
    kFreeze,       ///< the pose stops changing while still publishing
    kSlide,        ///< the pose drifts at slide_velocity_mps (odometry frame) on top of motion
    kDropout,      ///< nothing is published
  };
  std::string name;                          ///< label from the scenario file
  Kind kind = Kind::kUnderReport;
  double t_start_s = 0.0;                    ///< [s] since drive start
  double t_end_s = 0.0;                      ///< [s] since drive start
  double scale = 0.3;                        ///< kUnderReport: reported/true translation [-]
  Vec3 slide_velocity_mps = Vec3::Zero();    ///< kSlide: spurious drift, odometry frame [m/s]
};
const char* ToString(LidarDegradation::Kind k);

/// The LiDAR-inertial odometry output model (poses T_odom_lidar at the LiDAR rate).
struct LidarOdometryParams {
  double first_sample_s = 0.05;            ///< first scan time after drive start [s]
  // Map-based LIO: the output is a slowly drifting chain (scale, yaw, height drift, random walk
  // per distance, persistent jumps) plus a non-accumulating registration jitter on each pose.
  double jitter_rot_rad = 4.0e-4;          ///< per-pose rotation jitter σ per axis [rad]
  double jitter_trans_m = 0.008;           ///< per-pose translation jitter σ per axis [m]
  double step_trans_noise_frac = 0.003;    ///< accumulating σ per axis ∝ step length [-]
  double rot_walk_rad_per_sqrt_m = 2.0e-5; ///< accumulating rotation random walk [rad/√m]
  double scale_error_sigma = 0.006;        ///< initial translation scale error σ [-]
  double scale_walk_per_sqrt_m = 1.0e-4;   ///< scale error random walk [1/√m]
  double yaw_drift_sigma_rad_per_m = 5.0e-5;  ///< yaw drift rate σ per distance [rad/m]
  double yaw_drift_walk_rad_per_m_sqrt_m = 5.0e-7;  ///< random walk of that rate [rad/m/√m]
  double z_drift_sigma = 0.002;            ///< vertical drift per distance σ [m/m]
  double tilt_walk_rad_per_sqrt_s = 2.0e-4;  ///< roll/pitch output error random walk [rad/√s]
  double tilt_bound_rad = 0.003;           ///< roll/pitch error is clamped (gravity-bounded) [rad]
  double outlier_rate_per_s = 0.01;        ///< rare registration failures [1/s]
  double outlier_trans_m = 0.5;            ///< σ of the jump per axis [m] (persists)
  double outlier_rot_rad = 0.015;          ///< σ of the rotation jump per axis [rad]
  double latency_mean_s = 0.045;           ///< output latency, mean (publish = sample + latency)
  double latency_jitter_s = 0.015;         ///< output latency uniform jitter half-width [s]
  std::vector<LidarDegradation> degradations;
  Status Validate() const;
};

struct ScenarioParams {
  std::string name = "unnamed";            ///< short scenario name (dataset folder prefix)
  std::string description;                 ///< one line of prose
  int64_t t0_ns = 1'700'000'000LL * 1'000'000'000LL;  ///< host epoch of drive start [ns]
  double initial_rest_s = 1.5;             ///< standstill before the drive starts [s]
  double final_rest_s = 1.0;               ///< standstill after arriving [s]
  std::vector<RouteWaypoint> route;        ///< ≥ 2 waypoints, driven in order
  TerrainParams terrain;
  DynamicsParams dynamics;
  ImuSimParams imu;
  LidarOdometryParams lidar;
  /// Radar scene parameters passed through untouched to the radar scene generator (densities of
  /// rocks/bushes/trees, moving objects, interference rate …); see roamer/sim/radar_scene.h.
  std::map<std::string, double> radar_scene;
  /// Truth minus nominal calibration (radar rotation, radar/LiDAR time offsets); zero = the truth
  /// is vehicle.yaml. See roamer/sim/calibration_error.h for the sign conventions.
  CalibrationError calibration_error;
  Status Validate() const;
};

}  // namespace roamer::sim
