#pragma once
// One evaluation of an estimate against the truth: association, optional time window, APE, RPE
// (10 m by default) and body-frame velocity errors, as a report, a JSON object and a table.
// Definitions in roamer/eval/metrics.h; how to cross-check with evo in common/eval/README.md.
#include <optional>
#include <string>
#include <vector>

#include "roamer/core/status.h"
#include "roamer/eval/metrics.h"

namespace roamer::eval {

struct EvalOptions {
  AssociationParams association;                ///< pose and velocity association
  double rpe_delta_m = 10.0;                    ///< RPE delta along the path [m]
  PairsFrom pairs_from = PairsFrom::kEstimate;  ///< whose path defines the RPE pairs (evo: est)
  Alignment alignment = Alignment::kNone;       ///< APE alignment (RPE is invariant to it)
  std::optional<double> t0_s;                   ///< window start [s]; see absolute_time
  std::optional<double> t1_s;                   ///< window end [s]
  bool absolute_time = false;                   ///< t0/t1 are TUM stamps; else seconds after the
                                                ///< first truth pose
  Status Validate() const;
};

struct EvalInputs {
  std::vector<TumPose> truth;             ///< T_world_imu, truth
  std::vector<VelocitySample> truth_vel;  ///< body frame, truth (may be empty: no velocity)
  std::vector<TumPose> est;               ///< T_world_imu, estimate
  std::vector<VelocitySample> est_vel;    ///< body frame, estimate (may be empty)
};

struct EvalReport {
  size_t truth_poses = 0, est_poses = 0;  ///< inputs
  size_t poses_matched = 0;               ///< associated and inside the window
  size_t poses_unmatched = 0;             ///< estimate poses without truth
  size_t vel_matched = 0, vel_unmatched = 0;
  int64_t window_start_ns = 0, window_end_ns = 0;  ///< effective window (stamps)
  double path_length_m = 0.0;                      ///< truth path length inside the window [m]
  double duration_s = 0.0;                         ///< of the matched poses [s]
  ApeResult ape;
  RpeResult rpe;
  bool has_velocity = false;
  VelocityErrors vel;
  std::vector<std::string> warnings;  ///< e.g. "RPE: no 10 m pairs"
};

/// Errors only when nothing can be evaluated (no associated pose in the window).
Result<EvalReport> Evaluate(const EvalInputs& in, const EvalOptions& options);

/// A flat JSON object: rpe10_full_rmse, rpe10_full_std, rpe10_trans_rmse_m, rpe10_trans_std_m,
/// ape_trans_rmse_m, vel_fwd_rmse_mps, vel_fwd_std_mps, vel_lat_rmse_mps, vel_vert_rmse_mps and
/// more (counts, means, maxima, the options). Undefined values are null. "rpe10" is the key name
/// whatever the delta (the delta is in "rpe_delta_m").
std::string ToJson(const EvalReport& r, const EvalOptions& options);
/// A human-readable table.
std::string FormatTable(const EvalReport& r, const EvalOptions& options);

}  // namespace roamer::eval
