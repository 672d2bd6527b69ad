#pragma once
// A Doppler point-cloud radar (the kind most automotive radars are: one scan = a list of
// detections with position, radial speed and SNR) rendered from the same world the EchoDrive
// model uses: the radar scene's static reflectors and movers (radar_scene.h) and the terrain.
//
// Per scan at the IMU truth state s (radar kinematics as the beam synthesizer's RadarMotion):
//   - static reflector at p (radar frame), range r, bearing u = p / r, inside the field of view:
//     SNR = snr_1m2_at_10m_db + 10 log10(σ) − 40 log10(r / 10 m) + N(0, snr_sigma_db²);
//     detected when SNR ≥ detection_snr_db; reported position r' u' with r' = r + N(0, σ_r²) and
//     u' the bearing perturbed by N(0, σ_az²), N(0, σ_el²); radial speed −uᵀ v_R + N(0, σ_v²)
//     (the true bearing: angle noise does not enter the Doppler measurement itself);
//   - ground clutter: `ground_points_per_scan` (Poisson) detections at uniform azimuth in the FOV
//     and uniform ground range in [min, max], on the terrain surface, static (same model);
//   - movers active at the scan time: radial speed uᵀ(R_radar_worldᵀ v_obj − v_R) — outliers for
//     an ego-velocity fit;
//   - ghosts (multipath): `ghost_points_per_scan` (Poisson) points at uniform positions in the FOV
//     with radial speed uniform in ±ghost_speed_max_mps — outliers too.
// No occlusion is modelled. At most max_points detections are kept (strongest first).
// Determinism: a scan is a pure function of (seed, scan index, state).
#include <cstdint>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/radar_points.h"
#include "roamer/core/status.h"
#include "roamer/sim/radar_scene.h"
#include "roamer/sim/world.h"

namespace roamer::sim {

struct PointCloudRadarParams {
  double rate_hz = 10.0;                ///< scans per second
  double fov_azimuth_half_deg = 60.0;   ///< half field of view in azimuth [deg]
  double fov_elevation_half_deg = 15.0; ///< half field of view in elevation [deg]
  double min_range_m = 1.0;
  double max_range_m = 80.0;
  double snr_1m2_at_10m_db = 32.0;      ///< SNR of a 1 m² target at 10 m [dB]
  double snr_sigma_db = 2.0;            ///< per-detection SNR fluctuation [dB]
  double detection_snr_db = 10.0;       ///< detection threshold [dB]
  double range_sigma_m = 0.05;
  double azimuth_sigma_deg = 0.5;
  double elevation_sigma_deg = 1.0;
  double doppler_sigma_mps = 0.03;      ///< radial speed noise [m/s]
  double ground_points_per_scan = 30.0; ///< mean clutter detections on the ground
  double ground_rcs_dbsm = 5.0;         ///< their RCS (they pass the SNR test like any target)
  double ghost_points_per_scan = 3.0;   ///< mean multipath ghosts per scan
  double ghost_speed_max_mps = 15.0;    ///< ghost radial speeds uniform in ± this [m/s]
  int max_points = 256;
  Status Validate() const;
};

/// What each rendered point is (tests score rejection rates with it).
enum class PointTruth : uint8_t { kStatic = 0, kGround = 1, kMover = 2, kGhost = 3 };

struct RenderedScan {
  RadarPointCloud cloud;
  std::vector<PointTruth> truth;   ///< one per point
  Vec3 v_radar_mps = Vec3::Zero(); ///< the true radar velocity (radar frame)
};

class PointCloudRadarModel {
 public:
  /// The terrain must outlive the model; the scene is copied.
  PointCloudRadarModel(const PointCloudRadarParams& params, const Pose3& T_imu_radar, const TerrainModel& terrain,
                       const RadarScene& scene, uint64_t seed);
  /// Scan `index` taken at IMU state `imu_state` (stamp = stamp_ns).
  RenderedScan Render(const TruthState& imu_state, uint64_t index, int64_t stamp_ns) const;
  /// Number of scans in [0, duration_s] at rate_hz (scan n at t = n / rate_hz).
  uint64_t ScanCount(double duration_s) const;
  double ScanTime(uint64_t index) const { return static_cast<double>(index) / params_.rate_hz; }
  const PointCloudRadarParams& params() const { return params_; }

 private:
  PointCloudRadarParams params_;
  Pose3 T_imu_radar_;
  const TerrainModel& terrain_;
  RadarScene scene_;
  uint64_t seed_;
};

}  // namespace roamer::sim
