#pragma once
// What the smoother says about itself (the models: PX4 ekf2's estimator_status test ratios,
// Autoware's localization diagnostics): per sensor what was fused, rejected or too late over the
// last second, the normalised innovation test ratio, time since the last fused measurement; solve
// time and iterations over the last second; the caller's input backlog; the degradation level.
// Plain data, filled by FixedLagSmoother::status(); the service sends it on roamer/estimator_status.
//
// Test ratio. r is the measurement's whitened residual, r = L⁻¹(h(x) − z) with LLᵀ its noise
// covariance (what its factor returns: radar 1-d, σ = radar_sigma_mps; LiDAR 6-d, the odometry's
// covariance × lidar_cov_scale), evaluated at the estimate before the measurement is fused: when
// it first enters a solve, at the nodes' values then (previous solution, new nodes strapdown
// propagated). ratio = |r| / gate, with a chi-square gate on |r|²:
//   radar  gate = radar_gate_sigma = 3.0   (χ²₁(0.9973): 3 σ),
//   LiDAR  gate = lidar_gate_sigma = 4.74  (√χ²₆(0.999)),
// so a consistent sensor has ratio > 1 for 0.3 % (radar) / 0.1 % (LiDAR) of its measurements.
// ratio ≤ 1 counts as fused; ratio > 1 counts as rejected: the factor stays in the window but its
// Huber loss weighs it by huber/|r| (radar ≤ 1/3, LiDAR ≤ 0.75 at the gate, → 0 for gross outliers),
// so its pull on the estimate is bounded; no measurement is removed by the gate (the estimate is
// what it was without this status). Unlike PX4's innovation variance (HPHᵀ + R) the denominator is
// the measurement noise alone: the window's state uncertainty is not added (it is small against
// radar's 0.1 m/s once converged, and not available per measurement without a covariance solve).
// test_ratio is the median over the last second (one bad beam among 60 does not raise it; a radar
// that disagrees with the estimate does), test_ratio_max the largest.
//
// Time. "Last second" and "last 0.5 s" are estimator time (IMU stamps); since_fused_s is the newest
// IMU stamp minus the sample time of the newest fused measurement (it includes the sensor's latency).
#include <cstdint>
#include <deque>
#include <vector>

#include "roamer/estimation/degradation.h"

namespace ceres {
class CostFunction;
}

namespace roamer::estimation {

/// Chi-square gates of the test ratios (see file comment) [σ].
inline constexpr double kRadarGateSigma = 3.0;
inline constexpr double kLidarGateSigma = 4.74;
/// A sensor counts as fused on the State (kFlagRadarFused / kFlagLidarFused) when a measurement
/// sampled at most this long before the newest IMU stamp was fused [s].
inline constexpr double kFusedRecentS = 0.5;

struct SensorFusionStatus {
  double test_ratio = -1.0;       ///< median over the last second (−1: none evaluated)
  double test_ratio_max = -1.0;   ///< largest over the last second (−1: none)
  uint32_t fused = 0;             ///< last second: inside the gate (IMU: samples accepted)
  uint32_t rejected = 0;          ///< last second: outside the gate (IMU: invalid, clipped, out of order)
  uint32_t too_late = 0;          ///< last second: older than the window when processed, dropped
  uint32_t decimated = 0;         ///< last second: left out by degradation level 3 (radar)
  double since_fused_s = -1.0;    ///< newest IMU stamp − newest fused sample time [s] (−1: never)
};

struct SmootherStatus {
  int64_t stamp_ns = 0;           ///< newest IMU sample time (estimator time) [ns]
  SensorFusionStatus imu, lidar, radar;
  uint32_t solves = 0;            ///< solves in the last second
  uint32_t skipped_solves = 0;    ///< solves left out by degradation (last second)
  double solve_time_p50_s = 0.0;  ///< median wall time of those solves [s]
  double solve_time_max_s = 0.0;
  double iterations_mean = 0.0;   ///< Ceres iterations per solve, mean and max (last second)
  uint32_t iterations_max = 0;
  uint32_t input_backlog = 0;     ///< as last told by SetLoad (events waiting)
  double behind_s = 0.0;          ///< as last told by SetLoad [s]
  DegradationLevel degradation = DegradationLevel::kNominal;
  uint32_t flags = 0;             ///< kFlagRadarFused | kFlagLidarFused | kFlagBehind | kFlagEstimatorDegraded
  int window_nodes = 0;
  uint32_t pending = 0;           ///< measurements buffered until the IMU passes their stamp
};

/// Sliding one-second record of the smoother's decisions (estimator time).
class SmootherStatusTracker {
 public:
  enum Sensor { kImu = 0, kLidar = 1, kRadar = 2 };
  enum Outcome : uint8_t { kFused = 0, kRejected = 1, kTooLate = 2, kDecimated = 3 };

  /// Advances the estimator clock (newest IMU stamp) and drops what is older than 1 s.
  void SetClock(int64_t now_ns);
  /// A measurement of `sensor` sampled at stamp_ns, evaluated (LiDAR/radar) with whitened
  /// residual norm |r|: fused if |r| ≤ gate, else rejected.
  void OnEvaluated(Sensor sensor, int64_t stamp_ns, double whitened_norm);
  void OnImu(int64_t stamp_ns, bool accepted);
  void On(Sensor sensor, Outcome outcome);
  void OnSolve(double solve_s, int iterations);
  void OnSkippedSolve();

  /// The kFlagRadarFused / kFlagLidarFused bits (used: which of them the mode fuses).
  uint32_t FusedFlags(bool uses_lidar, bool uses_radar) const;
  /// Fills the per-sensor and solve parts of a snapshot.
  void Fill(SmootherStatus* out) const;

 private:
  struct Event {
    int64_t t_ns;
    Outcome outcome;
    double ratio;  ///< < 0: not evaluated
  };
  struct PerSensor {
    std::deque<Event> events;
    int64_t last_fused_stamp_ns = -1;
  };
  struct SolveEvent {
    int64_t t_ns;
    double solve_s;
    int iterations;  ///< < 0: a skipped solve
  };
  void Trim();
  static void FillSensor(const PerSensor& s, int64_t now_ns, SensorFusionStatus* out);

  int64_t now_ns_ = 0;
  PerSensor sensors_[3];
  std::deque<SolveEvent> solves_;
};

/// |r| of a factor at the given parameter blocks (whitened residual norm); −1 if it cannot be
/// evaluated or is not finite.
double WhitenedResidualNorm(const ceres::CostFunction& cost, const std::vector<double*>& blocks);

}  // namespace roamer::estimation
