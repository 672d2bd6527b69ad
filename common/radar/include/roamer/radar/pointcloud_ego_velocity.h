#pragma once
// Ego-velocity of a Doppler point-cloud radar from one scan (REVE's approach: Doer & Trommer,
// "An EKF Based Approach to Radar Inertial Odometry", MFI 2020; Kellner et al., "Instantaneous
// ego-motion estimation using Doppler radar", ITSC 2013).
//
// Model: a static target seen at unit bearing u_i (radar frame) has the range rate
//   v_d,i = −u_iᵀ v_R                                                          (1)
// with v_R the radar's velocity in its own frame. Stacking the scan: b = H v_R, H = [−u_iᵀ].
// Movers and multipath ghosts violate (1), so:
//   1. gate: finite values, range in [min_range_m, max_range_m], SNR ≥ min_snr_db,
//      |v_d| ≤ max_abs_radial_speed_mps;
//   2. RANSAC: `ransac_iterations` minimal sets of 3 points (2 in 2-D, below), v_R from the
//      3 × 3 system (a set with |det H| < 1e-3 is skipped), inliers |b_i − h_iᵀ v_R| ≤
//      inlier_threshold_mps; the largest set wins (ties: the smaller residual sum);
//   3. least squares on the inliers, the inliers re-selected with that fit, least squares again:
//      v̂ = (HᵀH)⁻¹ Hᵀ b,  Σ = s² (HᵀH)⁻¹,  s² = max(Σ r_i² / (n − 3), sigma_floor_mps²).
// Degeneracy: a scan whose usable points span less than min_elevation_spread_deg in elevation
// (a planar radar, or all points on a flat ring) does not observe the vertical axis. It is solved
// in 2-D (v_x, v_y with v_z's column dropped) and flagged `vertical_unobserved`; the 3-D result
// is then not valid. Azimuth spread below min_azimuth_spread_deg, or the smallest eigenvalue of
// HᵀH below min_information_ratio × the largest, make the scan `degenerate` (not valid).
// Outputs: the 3-D velocity with covariance, and the inliers as radial-speed measurements (the
// smoother's radial-speed factor, at the scan time), at most max_radial_per_scan spread evenly in
// azimuth. Deterministic: the sampler is seeded from (seed, scan seq).
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/measurements.h"
#include "roamer/core/param_table.h"
#include "roamer/core/radar_points.h"
#include "roamer/core/status.h"

namespace roamer::radar {

struct PointCloudEgoVelocityParams {
  double min_range_m = 1.0;                ///< nearer points are dropped [m]
  double max_range_m = 100.0;              ///< [m]
  double min_snr_db = -1e9;                ///< weaker points are dropped [dB]
  double max_abs_radial_speed_mps = 40.0;  ///< implausible range rates are dropped [m/s]
  int ransac_iterations = 100;             ///< minimal sets tried per scan
  double inlier_threshold_mps = 0.15;      ///< |residual| of an inlier [m/s]
  int min_inliers = 8;                     ///< fewer: no consensus
  double min_azimuth_spread_deg = 10.0;    ///< inliers' azimuth range below this: degenerate [deg]
  double min_elevation_spread_deg = 2.0;   ///< usable points' elevation range below: 2-D solve [deg]
  double min_information_ratio = 1e-4;     ///< λ_min / λ_max of HᵀH below: degenerate
  double sigma_floor_mps = 0.02;           ///< lower bound of the residual σ in the covariance [m/s]
  int max_radial_per_scan = 8;             ///< radial-speed outputs per scan (0 = every inlier)
  uint64_t seed = 1;                       ///< RANSAC sampler seed
  Status Validate() const;
};

/// The radar driver file's optional `radar.pointcloud:` map (keys relative to it).
const ParamTable<PointCloudEgoVelocityParams>& PointCloudEgoVelocityParamTable();

enum class EgoVelocityStatus : uint8_t {
  kOk = 0,
  kTooFewPoints = 1,   ///< fewer usable points than min_inliers
  kNoConsensus = 2,    ///< the best set had fewer than min_inliers
  kDegenerate = 3,     ///< azimuth spread or information too small
};
const char* ToString(EgoVelocityStatus s);

struct EgoVelocityEstimate {
  int64_t stamp_ns = 0;
  uint32_t seq = 0;
  EgoVelocityStatus status = EgoVelocityStatus::kTooFewPoints;
  bool valid = false;                 ///< 3-D velocity usable (status kOk, vertical observed)
  bool vertical_unobserved = false;   ///< solved in 2-D: v_z is 0 and not estimated
  Vec3 v_radar_mps = Vec3::Zero();    ///< radar velocity in the radar frame [m/s]
  Mat3 covariance = Mat3::Identity(); ///< of v_radar_mps [m²/s²]
  int points = 0;                     ///< in the scan
  int dropped_non_finite = 0;         ///< NaN/inf coordinates or speed
  int dropped_gate = 0;               ///< outside range/SNR/speed gates
  int inliers = 0;
  double residual_rms_mps = 0.0;      ///< over the inliers
  double azimuth_spread_deg = 0.0, elevation_spread_deg = 0.0;
  std::vector<int> inlier_indices;    ///< into the scan's points
  /// The inliers as radial-speed measurements (valid; doppler_bin −1; votes = inlier count).
  std::vector<RadarVelocityMeasurement> radial;
};

class PointCloudEgoVelocity {
 public:
  explicit PointCloudEgoVelocity(const PointCloudEgoVelocityParams& p) : p_(p) {}
  EgoVelocityEstimate Process(const RadarPointCloud& scan) const;
  const PointCloudEgoVelocityParams& params() const { return p_; }

 private:
  PointCloudEgoVelocityParams p_;
};

}  // namespace roamer::radar
