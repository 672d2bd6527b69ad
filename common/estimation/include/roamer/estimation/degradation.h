#pragma once
// Degradation on purpose: when the smoother cannot keep up, it gives up accuracy in steps instead
// of falling behind, says so (level in SmootherStatus, kFlagEstimatorDegraded on the State), and
// steps back to nominal once it has caught up.
//
// Levels (each includes the ones below it):
//   1 kFewerIterations: Ceres' cap drops from max_iterations to reduced_iterations. The window is
//                       warm-started at the previous solution (1-3 iterations converge, smoother.h),
//                       so this costs little accuracy and ~half of a solve's time.
//   2 kSkipSolves:      a solve only every solve_every_nodes grid nodes; between solves the
//                       IMU-rate output dead-reckons from the newest solved node (as between any
//                       two solves), and marginalisation waits for the next solve (the window is
//                       at most (solve_every_nodes − 1) node periods longer than lag_s, never
//                       inconsistent: nodes, factors and the prior are only touched at a solve).
//   3 kDecimateRadar:   one valid radar beam in radar_keep_one_in enters the window (the others are
//                       counted as decimated): fewer residual blocks per solve.
// Overload signal: the caller's input backlog or how far it is behind (SetLoad), or the last solve's
// wall time over solve_budget_s. Hysteresis in estimator time (IMU stamps): overloaded for
// raise_after_s at a level → one level up; not overloaded for lower_after_s → one level down.
//
// Determinism: off by default (enabled = false: level 0 whatever the load, the solver untouched).
// With enabled and solve_budget_s = 0 the level depends only on what the caller passes to
// SetLoad at which IMU sample, so a replay of the same calls gives the same result; the solve-time
// input is wall-clock and is for the live service only.
#include <cstdint>

#include "roamer/core/status.h"

namespace roamer::estimation {

enum class DegradationLevel : uint8_t {
  kNominal = 0,
  kFewerIterations = 1,
  kSkipSolves = 2,
  kDecimateRadar = 3,
};
const char* ToString(DegradationLevel l);

struct DegradationParams {
  bool enabled = false;              ///< false: never degrades (offline runner, library default)
  double solve_budget_s = 0.0;       ///< a solve longer than this is overload [s] (wall clock); 0: not used
  uint32_t max_backlog = 200;        ///< more input events waiting than this is overload
  double max_behind_s = 0.25;        ///< the caller's inputs waiting longer than this is overload [s]
  double raise_after_s = 0.3;        ///< overloaded this long at a level → next level [s, IMU time]
  double lower_after_s = 2.0;        ///< caught up this long → one level down [s, IMU time]
  int reduced_iterations = 2;        ///< Ceres iteration cap from level 1 on
  int solve_every_nodes = 3;         ///< from level 2 on: a solve every this many new nodes
  int radar_keep_one_in = 3;         ///< level 3: one valid beam in this many is used
  Status Validate() const;
};

/// The level's state machine; the smoother asks it at its decision points (smoother.cpp hooks).
class DegradationController {
 public:
  explicit DegradationController(const DegradationParams& p) : p_(p) {}

  /// The caller's load: input events waiting, and how long the oldest waited [s].
  void SetLoad(uint32_t backlog, double behind_s);
  /// Wall time of the solve just done [s] (ignored unless enabled and solve_budget_s > 0).
  void OnSolveTime(double solve_s);
  /// Steps the level at an IMU sample (estimator time).
  void Update(int64_t now_ns);
  /// A node was created (counts towards the next solve at level ≥ 2).
  void OnNode() { ++nodes_since_solve_; }
  /// A solve is due by the node policy: may it run? False counts a skipped solve once per node.
  [[nodiscard]] bool AllowSolve();
  /// A solve ran.
  void OnSolve() { nodes_since_solve_ = 0; counted_skip_at_ = -1; }
  /// Ceres' iteration cap at the current level.
  int Iterations(int nominal) const;
  /// Whether the next valid radar beam enters the window (false: decimated).
  [[nodiscard]] bool KeepRadarBeam();

  DegradationLevel level() const { return level_; }
  /// The caller's load (or the last solve) is beyond its bounds right now.
  bool behind() const;
  uint32_t backlog() const { return backlog_; }
  double behind_s() const { return behind_s_; }
  uint64_t skipped_solves() const { return skipped_solves_; }
  uint64_t level_changes() const { return level_changes_; }

 private:
  DegradationParams p_;
  DegradationLevel level_ = DegradationLevel::kNominal;
  uint32_t backlog_ = 0;
  double behind_s_ = 0.0;
  bool over_budget_ = false;
  int64_t overloaded_since_ns_ = -1, calm_since_ns_ = -1, last_change_ns_ = -1;
  int nodes_since_solve_ = 0;
  int counted_skip_at_ = -1;
  uint64_t skipped_solves_ = 0, level_changes_ = 0;
  uint64_t radar_seen_ = 0;
};

}  // namespace roamer::estimation
