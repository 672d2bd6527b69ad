#pragma once
// FixedLagSmoother: the ROAMER estimator (paper, "State Estimation using Factor Graphs") on Ceres.
// PX4-EKF2-style API: feed samples with Add*(), read LatestState() or take the callbacks; the
// core knows nothing of DDS, files or clocks.
//
// Graph. State per node: pose T_world_imu (double[7], PoseManifold), velocity v_world (double[3]),
// bias [b_a; b_g] (double[6]). Factors: IMU preintegration between consecutive nodes; LiDAR
// relative pose between the nodes at the scan times (Huber); radar forward-velocity or
// radial-speed per beam (Huber); zero velocity + zero relative motion at standstill; a tilt prior
// (roll, pitch) and a velocity/bias prior at initialisation; the marginalisation prior (Schur
// complement in square-root form, marginalization.h) of everything that left the window.
//
// Gauge. Position and yaw about gravity are unobservable (no GNSS, no map): every factor above is
// invariant to them. They are held by a GaugeAnchorFactor on the window's oldest node, at that
// node's values when it became the oldest, and never marginalised; no prior carries information on
// them (the initial/restart pose prior is tilt-only). Without the anchor the only hold on the gauge
// was the prior's weak, re-linearised information on it, and a converged solve slid the whole
// window along it: measured on default_s1, 3-7 m and 0.03-0.05 rad of yaw in one solve at cost
// changes < 0.2, 1 m jumps at the output and RPE10 0.99 m. The output covariance adds the anchor's
// absolute position/yaw uncertainty (carried from node to node) back to the window's relative one.
//
// Node policy (SmootherParams::node_policy):
//  * kGrid (default): a node every node_period_s (0.1 s) on a fixed grid, plus a node at the exact
//    time of each LiDAR scan (both ends of the relative pose). Why: the LiDAR factor relates two
//    poses, and a relative pose tied through two partial preintegrations would need a 4-node
//    factor and correlate the LiDAR noise with the IMU's; a node per scan is exact and costs
//    only 10 nodes/s. A free grid node closer than min_node_gap_s to a scan time is replaced by
//    the scan node (a grid node ties no measurement to its time), so the nodes do not bunch up.
//    The grid keeps nodes (and thus the IMU-rate output's base) coming when LiDAR is absent (RI,
//    dropout). 1.5 s lag → ~15–30 nodes: each solve is a few ms on one core.
//  * kPerImu: the paper's node per IMU sample (Graph-MSF); LiDAR scan times snap to the nearest
//    IMU node (≤ half a sample period, as the paper adds measurements to the closest node).
//    Solves every solve_period_s. 600 nodes in the window: kept for comparison (bench_smoother).
// Radar beams (~63 Hz) never get nodes: each is tied to its exact time through the partial
// preintegration from the preceding node (ImuPartialDelta), with ω = gyro interpolated at the beam
// time. Standstill zero-velocity factors sit on nodes.
//
// Time order. Measurements are buffered and processed in sample-time order up to the newest IMU
// stamp (IMU is the clock). A measurement older than the newest node but inside the window is a
// late measurement: it is inserted at its time (a LiDAR scan may add nodes between existing ones,
// splitting the IMU factor there). One older than the oldest node (already marginalised) is
// dropped and counted. Solving happens when a new grid node is created, so nothing waits for
// LiDAR: a LiDAR dropout adds no latency; SetLidarAvailable(false) only changes the reported mode.
// SetLidarDegraded() withholds the LiDAR factors whose scan lies in the flagged interval
// (removed if already in the window, rejected if they arrive later), until SetLidarDegraded(false).
//
// Code layout (ARCHITECTURE.md): this façade and the solve/marginalisation in src/smoother.cpp; the
// window's nodes in src/smoother/window.h; one terms file per measurement kind in
// src/smoother/{imu,lidar,radar,standstill,prior}_terms.cpp; the start in initial_state.h; input
// checks in input_checks.h; the covariance in covariance.cpp, on the linearisation
// (linearization.h) the marginalisation uses too.
//
// Determinism: Ceres runs single-threaded with a fixed iteration cap and no wall-clock limit, so
// the same inputs in the same order give bit-identical outputs.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "roamer/core/measurements.h"
#include "roamer/core/vehicle.h"
#include "roamer/estimation/estimator_state.h"
#include "roamer/estimation/smoother_params.h"
#include "roamer/estimation/smoother_status.h"
#include "roamer/formats/input_log.h"

namespace roamer::estimation {

/// Counters for the health topic and tests.
struct SmootherCounters {
  uint64_t imu_received = 0;
  uint64_t imu_dropped_invalid = 0;       ///< NaN/inf values
  uint64_t imu_dropped_out_of_order = 0;  ///< stamp not after the previous sample
  uint64_t imu_dropped_clipped = 0;       ///< flagged clipped (kImuStatusClipMask): not a measurement
  uint64_t imu_gaps = 0;                  ///< consecutive samples more than 5 periods apart
  uint64_t lidar_received = 0;
  uint64_t lidar_used = 0;                ///< LiDAR factors added
  uint64_t lidar_late_inserted = 0;       ///< scan end older than the newest node when processed
  uint64_t lidar_too_old_dropped = 0;     ///< scan start before the oldest node of the window
  uint64_t lidar_withheld = 0;            ///< in a degraded interval (or LiDAR not in the mode)
  uint64_t lidar_invalid = 0;             ///< NaN, non-positive interval, bad covariance
  uint64_t lidar_dropped_overlap = 0;     ///< interval overlaps a LiDAR factor already in the window
  uint64_t radar_received = 0;
  uint64_t radar_used = 0;                ///< radar factors added
  uint64_t radar_not_valid = 0;           ///< beams flagged invalid by the DSP (no velocity)
  uint64_t radar_late_inserted = 0;       ///< beam older than the newest node when processed
  uint64_t radar_too_old_dropped = 0;
  uint64_t radar_invalid = 0;             ///< NaN or implausible speed
  uint64_t radar_decimated = 0;           ///< left out at degradation level 3 (degradation.h)
  uint64_t solves_skipped = 0;            ///< due solves left out at degradation level >= 2
  uint64_t before_init_dropped = 0;       ///< LiDAR/radar sampled before initialisation
  uint64_t nodes_created = 0;
  uint64_t nodes_marginalised = 0;
  uint64_t marginalisation_failures = 0;  ///< prior not formed (previous prior kept)
  uint64_t standstill_nodes = 0;
  uint64_t solves = 0;
  uint64_t solve_failures = 0;            ///< Ceres reported failure (state kept)
  uint64_t repropagations = 0;
  double last_solve_time_s = 0.0;         ///< wall time of the last solve (incl. covariance) [s]
  double max_solve_time_s = 0.0;
  double total_solve_time_s = 0.0;
  double last_covariance_time_s = 0.0;

  /// Calls v(name, value) for every count above (uint64_t), so that an exporter (the health topic,
  /// a JSON summary) forgets none; the solve times are not counts and are exported by name.
  template <class V>
  void ForEachCounter(V&& v) const {
    v("imu_received", imu_received);
    v("imu_dropped_invalid", imu_dropped_invalid);
    v("imu_dropped_out_of_order", imu_dropped_out_of_order);
    v("imu_dropped_clipped", imu_dropped_clipped);
    v("imu_gaps", imu_gaps);
    v("lidar_received", lidar_received);
    v("lidar_used", lidar_used);
    v("lidar_late_inserted", lidar_late_inserted);
    v("lidar_too_old_dropped", lidar_too_old_dropped);
    v("lidar_withheld", lidar_withheld);
    v("lidar_invalid", lidar_invalid);
    v("lidar_dropped_overlap", lidar_dropped_overlap);
    v("radar_received", radar_received);
    v("radar_used", radar_used);
    v("radar_not_valid", radar_not_valid);
    v("radar_late_inserted", radar_late_inserted);
    v("radar_too_old_dropped", radar_too_old_dropped);
    v("radar_invalid", radar_invalid);
    v("radar_decimated", radar_decimated);
    v("before_init_dropped", before_init_dropped);
    v("nodes_created", nodes_created);
    v("nodes_marginalised", nodes_marginalised);
    v("marginalisation_failures", marginalisation_failures);
    v("standstill_nodes", standstill_nodes);
    v("solves", solves);
    v("solve_failures", solve_failures);
    v("solves_skipped", solves_skipped);
    v("repropagations", repropagations);
  }
};
/// A field added above must be added to ForEachCounter too: this size (counts plus the four solve
/// times, 8 bytes each) is the reminder.
static_assert(sizeof(SmootherCounters) == (28 + 4) * sizeof(uint64_t), "SmootherCounters changed: update ForEachCounter");

/// The block_elimination solve's work in one solve (all 0 with Ceres).
struct SolveWork {
  int linearisations = 0;      ///< passes over the terms (the initial one, one per step tried)
  int terms_evaluated = 0;     ///< cost function evaluations over those passes
  int terms_reused = 0;        ///< cached linearisations added unchanged (blocks bitwise equal)
  int terms_linear_model = 0;  ///< terms added by their linear model (relinearize_threshold)
};

/// One optimisation's result: the smoothed newest node and the solve's cost.
struct SmoothedOutput {
  EstimatorState state;        ///< newest node after the solve (flags has kFlagSmoothed)
  double solve_time_s = 0.0;   ///< wall time of problem build + solve + covariance [s]
  int iterations = 0;
  bool converged = false;      ///< Ceres reached a tolerance (not the iteration cap)
  double initial_cost = 0.0;   ///< Ceres cost before / after the solve
  double final_cost = 0.0;
  int nodes = 0;               ///< nodes in the window
  int residual_blocks = 0;
  SolveWork work;
};

/// The online calibration states (smoother.calibration.*) after the last solve. Conventions:
/// a beam stamped t was taken at t − radar_time_offset_s; R_imu_radar = R_nominal Exp(δφ).
/// σ are the marginal standard deviations of the window (prior and marginalisation included);
/// 0 before the first covariance. `*_held`: the window lacked the excitation and the state was
/// held at its estimate in the last solve (CalibrationParams).
struct CalibrationEstimate {
  bool radar_time_offset_enabled = false;
  bool radar_rotation_enabled = false;
  double radar_time_offset_s = 0.0;        ///< δt_radar [s]
  double radar_time_offset_sigma_s = 0.0;  ///< [s]
  Vec3 radar_rotation_rad = Vec3::Zero();  ///< δφ_radar (radar axes x, y, z) [rad]
  Vec3 radar_rotation_sigma_rad = Vec3::Zero();  ///< [rad]
  bool radar_time_offset_held = true;
  bool radar_yaw_held = true;
  bool radar_roll_pitch_held = true;
  bool lidar_time_offset_enabled = false;
  double lidar_time_offset_s = 0.0;        ///< δt_lidar: a LiDAR pose stamped t was taken at t − δt [s]
  double lidar_time_offset_sigma_s = 0.0;  ///< [s]
  bool lidar_time_offset_held = true;
};

class FixedLagSmoother {
 public:
  using StateCallback = std::function<void(const EstimatorState&)>;
  using SmoothedCallback = std::function<void(const SmoothedOutput&)>;

  /// params and vehicle must be valid (Validate()); invalid values are a programmer error here,
  /// the loaders report them with the key.
  FixedLagSmoother(const SmootherParams& params, const VehicleParams& vehicle);
  ~FixedLagSmoother();
  FixedLagSmoother(const FixedLagSmoother&) = delete;
  FixedLagSmoother& operator=(const FixedLagSmoother&) = delete;

  /// The clock of the estimator: buffers, initialises, creates nodes, processes the buffered
  /// measurements up to this stamp, solves, and emits the IMU-rate state.
  void AddImu(const ImuSample& s);
  /// Relative pose between two scans (IMU frame). Buffered until the IMU passes its stamp.
  void AddLidar(const LidarOdometryMeasurement& m);
  /// One beam's speed (valid or not; invalid beams are counted and feed only standstill logic).
  void AddRadar(const RadarVelocityMeasurement& m);
  /// The one event dispatch for every input source (the service, the offline runner, replays of
  /// an input log): each alternative goes to the call above that takes it, a sensor status to
  /// SetLidarAvailable / SetLidarDegraded / SetRadarAvailable, a prior to InitialiseFromState, a
  /// recorded load to SetLoad.
  void AddEvent(const formats::InputEvent& e);

  /// LiDAR dropout (false) / back (true): affects the reported mode and flags only; the smoother
  /// never waits for LiDAR.
  void SetLidarAvailable(bool available);
  /// LiDAR degraded from since_ns on (true), or recovered at until_ns (false): LiDAR factors with a
  /// scan end in a degraded interval are withheld.
  void SetLidarDegraded(bool degraded, int64_t stamp_ns);
  void SetRadarAvailable(bool available);

  /// Restart in motion from a prior state (e.g. the supervisor's last State). Its covariance is
  /// multiplied by params.restart_covariance_inflation; the first node is placed at the prior's
  /// stamp if the IMU buffer covers it, else at the first IMU sample after it with the pose
  /// extrapolated at constant velocity and the position variance grown by (|v|·gap)². Returns
  /// false (and does nothing) if already initialised or the prior is not finite.
  bool InitialiseFromState(const EstimatorState& prior);

  bool initialised() const;
  /// Why the smoother is not initialised yet (empty once initialised).
  std::string InitialisationStatus() const;
  /// The newest IMU-rate state (propagated from the newest optimised node).
  std::optional<EstimatorState> LatestState() const;
  /// The newest node after the last solve.
  std::optional<EstimatorState> LatestSmoothedState() const;
  /// Called with every IMU-rate state (inside AddImu).
  void SetStateCallback(StateCallback cb);
  /// Called after every solve (inside AddImu).
  void SetSmoothedCallback(SmoothedCallback cb);

  /// The caller's load (degradation.h): input events waiting and how long the oldest waited [s].
  /// Taken into account from the next IMU sample on; never called = no load (offline runner).
  void SetLoad(uint32_t input_backlog, double behind_s);
  /// What the smoother fused, rejected and dropped over the last second, its solves and its
  /// degradation level (smoother_status.h), at the newest IMU sample.
  SmootherStatus status() const;

  const SmootherCounters& counters() const;
  const SmootherParams& params() const;
  /// The online calibration states (all zero and disabled unless smoother.calibration.* is on).
  CalibrationEstimate calibration() const;
  OutputMode mode() const;
  /// Nodes currently in the window (diagnostics, tests).
  int window_nodes() const;
  /// Stamps of the nodes in the window (diagnostics, tests).
  std::vector<int64_t> window_stamps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roamer::estimation
