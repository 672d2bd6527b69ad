#pragma once
// The smoother's terms, one class (and one .cpp) per measurement kind. Each turns its buffered
// measurements into residual blocks on the window's nodes:
//   Process(m, ...)   the one place a measurement is fused (kept as an entry) or rejected (counted);
//   Refresh(...)      brings the entries' cost functions up to date with the node set and biases;
//   Collect(...)      appends its residual blocks (Term) for the solve, marginalisation, covariance;
//   OnNode*(t)        forgets what was tied to a node that left the window.
// The cost functions are owned here and borrowed by ceres::Problem (DO_NOT_TAKE_OWNERSHIP) and by
// the marginalisation (smoother_factor_glue.h). Internal to roamer_estimation.
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "roamer/core/measurements.h"
#include "roamer/core/vehicle.h"
#include "roamer/estimation/degradation.h"
#include "roamer/estimation/imu_preintegration.h"
#include "roamer/estimation/smoother.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/estimation/smoother_params.h"
#include "roamer/estimation/smoother_status.h"
#include "window.h"

namespace roamer::estimation {

/// Whether node n's biases moved past the re-propagation thresholds since a term was linearised
/// at (ba_lin, bg_lin): the radar and LiDAR terms rebuild what they integrated at the bias then.
inline bool BiasMovedSince(const Node& n, const Vec3& ba_lin, const Vec3& bg_lin, const SmootherParams& p) {
  return (n.ba() - ba_lin).norm() > p.repropagate_accel_bias_mps2 ||
         (n.bg() - bg_lin).norm() > p.repropagate_gyro_bias_radps;
}

struct InitialState;

/// IMU preintegration between consecutive nodes (imu_terms.cpp).
class ImuTerms {
 public:
  /// One factor per pair of consecutive nodes; rebuilt when the end node changed, re-propagated
  /// when the start node's bias moved past the params' thresholds.
  void Refresh(const Window& w, const SmootherImuBuffer& imu, const ImuNoiseParams& noise,
               const SmootherParams& params, double gravity_mps2, SmootherCounters* counters);
  void Collect(const Window& w, std::vector<Term>* out) const;
  void OnNodeRemoved(int64_t t_ns) { edges_.erase(t_ns); }

 private:
  struct Edge {
    int64_t t_end_ns = kNoNode;
    std::unique_ptr<ImuPreintegration> pre;
    OwnedCost factor;
  };
  std::map<int64_t, Edge> edges_;  ///< keyed by start node time
  std::vector<ImuIntegrationSample> samples_;  ///< Refresh's scratch: one edge's segments
};

/// LiDAR relative poses between the nodes at the scan times, Huber (lidar_terms.cpp).
class LidarTerms {
 public:
  /// Returns the node a scan time is tied to (created if needed).
  using NodeAt = std::function<Node*(int64_t)>;
  explicit LidarTerms(const SmootherParams& params);

  void Process(const LidarOdometryMeasurement& m, const Window& w, int64_t init_stamp_ns,
               const NodeAt& node_at, SmootherCounters* counters, SmootherStatusTracker* status);
  /// Test ratio of each scan entering its first solve, at the nodes' current values.
  void Evaluate(const Window& w, SmootherStatusTracker* status);
  /// Degraded from stamp on (withholds the factors already in the window whose scan end is at or
  /// after it), or recovered at stamp.
  void SetDegraded(bool degraded, int64_t stamp_ns, SmootherCounters* counters);
  bool degraded() const { return degraded_; }
  /// With the LiDAR time offset: (re)builds each factor's carries (lidar_time_offset_factor.h)
  /// over [t_k − δt̂, t_k] when δt̂ moved by more than 1 ms or an end node's bias past the
  /// re-propagation thresholds since they were built.
  void Refresh(const Window& w, const SmootherImuBuffer& imu, const ImuNoiseParams& noise, double gravity_mps2);
  void Collect(const Window& w, std::vector<Term>* out) const;
  /// Drops the factors tied to the marginalised node t (and their node references).
  void OnNodeMarginalised(int64_t t_ns, const Window& w);

 private:
  bool InDegradedInterval(int64_t t_ns) const;
  /// The factor's blocks: the two poses, or with the LiDAR time offset (smoother.calibration)
  /// poses and velocities and the window's offset block.
  std::vector<double*> Blocks(const Window& w, const Node& a, const Node& b) const;
  int64_t DegradedSince() const;

  struct Entry {
    LidarOdometryMeasurement m;
    int64_t t0_ns = 0, t1_ns = 0;  ///< node times (= scan times, or snapped for kPerImu)
    bool withheld = false;
    bool carried = false;            ///< the factor's carries are the IMU's (Refresh), at:
    double td_lin_s = 0.0;           ///< the LiDAR time offset δt̂ [s]
    /// the end nodes' biases [m/s², rad/s]
    Vec3 bias_lin_a[2] = {Vec3::Zero(), Vec3::Zero()}, bias_lin_g[2] = {Vec3::Zero(), Vec3::Zero()};
    OwnedCost factor;
    bool status_evaluated = false;  ///< test ratio taken (smoother_status.h)
  };
  const SmootherParams& params_;
  std::unique_ptr<ceres::LossFunction> huber_;
  bool degraded_ = false;
  std::vector<std::pair<int64_t, int64_t>> degraded_intervals_;  ///< [since, until]
  std::vector<std::unique_ptr<Entry>> entries_;
};

/// Radar speeds, each on the node preceding the beam through the partial preintegration to the
/// beam time, Huber (radar_terms.cpp).
class RadarTerms {
 public:
  explicit RadarTerms(const SmootherParams& params);

  /// Beams are decimated here when the degradation controller says so (counted).
  void Process(const RadarVelocityMeasurement& m, const Window& w, int64_t init_stamp_ns,
               SmootherCounters* counters, SmootherStatusTracker* status, DegradationController* degradation);
  /// Test ratio of each beam entering its first solve, at the nodes' current values.
  void Evaluate(const Window& w, SmootherStatusTracker* status);
  void Refresh(const Window& w, const SmootherImuBuffer& imu, const ImuNoiseParams& noise,
               const Pose3& T_imu_radar, double gravity_mps2);
  void Collect(const Window& w, std::vector<Term>* out) const;
  /// Drops the beams on or before the marginalised node t.
  void OnNodeMarginalised(int64_t t_ns);

 private:
  /// The factor's blocks: the node's, then the window's calibration blocks when calibrating.
  std::vector<double*> Blocks(const Window& w, const Node& n) const;

  struct Entry {
    RadarVelocityMeasurement m;
    int64_t node_t_ns = kNoNode;  ///< preceding node the factor is built on
    Vec3 bias_lin_a = Vec3::Zero(), bias_lin_g = Vec3::Zero();
    double td_lin_s = 0.0;  ///< radar time offset the lever arm's gyro was taken at (calibrating)
    OwnedCost factor;
    bool status_evaluated = false;  ///< test ratio taken (smoother_status.h)
  };
  const SmootherParams& params_;
  std::unique_ptr<ceres::LossFunction> huber_;
  std::vector<std::unique_ptr<Entry>> entries_;
  std::vector<Entry*> stale_;  ///< Refresh's scratch: the entries to rebuild
};

/// Online calibration of the radar (calibration_terms.cpp): the priors on the window's
/// calibration blocks (in the window until the first marginalisation folds them into the
/// marginalisation prior), their random walk as the window moves, the observability decision per
/// solve, and the estimate with its standard deviation after the solve.
class CalibrationTerms {
 public:
  explicit CalibrationTerms(const SmootherParams& params);
  /// The priors, while they are not yet part of the marginalisation prior.
  void Collect(const Window& w, std::vector<Term>* out) const;
  /// The priors to fold into a marginalisation (empty once folded or when calibration is off).
  std::vector<Term> PendingPriors(const Window& w) const;
  /// After a marginalisation: true if it succeeded (the priors now live in its prior), false if
  /// the prior was lost (the priors return to the window).
  void SetPriorsInMarginal(bool in_marginal) { priors_in_marginal_ = in_marginal; }
  /// The random walk of each estimated calibration block over dt_s [s] of window motion
  /// (CalibrationParams::*_random_walk_*), to apply to the marginalisation prior.
  void AddRandomWalks(const Window& w, double dt_s, MarginalizationPrior* prior) const;
  /// Adds the calibration blocks to the solve's problem, each held (constant, or a subset of the
  /// rotation's axes) where the window's motion does not excite it (CalibrationParams).
  void AddToProblem(ceres::Problem* problem, const Window& w);
  /// After the covariance: the marginal covariance of the Blocks() (in their order).
  void SetCovariance(const Eigen::MatrixXd& cov) { cov_ = cov; has_cov_ = true; }
  /// The blocks in the covariance's order (empty when calibration is off).
  std::vector<std::pair<double*, int>> Blocks(const Window& w) const;
  CalibrationEstimate Estimate(const Window& w) const;

 private:
  const SmootherParams& params_;
  std::unique_ptr<ceres::CostFunction> prior_td_, prior_dphi_, prior_lidar_td_;
  ceres::SubsetManifold hold_yaw_{3, {2}};
  ceres::SubsetManifold hold_roll_pitch_{3, {0, 1}};
  bool td_held_ = true, yaw_held_ = true, roll_pitch_held_ = true, lidar_td_held_ = true;
  bool priors_in_marginal_ = false;
  bool has_cov_ = false;
  Eigen::MatrixXd cov_;
};

/// Standstill: zero velocity on each still node, zero relative motion between consecutive still
/// nodes (standstill_terms.cpp). Which nodes are still is decided when they are created.
class StandstillTerms {
 public:
  void Refresh(const Window& w, const StandstillParams& params);
  void Collect(const Window& w, std::vector<Term>* out) const;
  void OnNodeRemoved(int64_t t_ns) {
    zero_motion_.erase(t_ns);
    zero_velocity_.erase(t_ns);
  }

 private:
  struct ZeroMotionEdge {
    int64_t t_end_ns = kNoNode;
    OwnedCost factor;
  };
  std::map<int64_t, ZeroMotionEdge> zero_motion_;
  std::map<int64_t, OwnedCost> zero_velocity_;  ///< per still node
};

/// The initial priors on the first node (tilt; velocity and bias), marginalised with it, and the
/// gauge anchor on the oldest node (prior_terms.cpp).
///
/// The anchor holds the oldest node's position and yaw at that node's values when it became the
/// oldest; it is never marginalised (the prior carries no gauge, marginalization.h). Its
/// absolute pose covariance is the one that node had when it was the newest: the window's
/// covariance is relative to the anchor, and the output adds the anchor's position and yaw
/// uncertainty back (AddAnchorUncertainty).
class PriorTerms {
 public:
  /// The initial priors of a start on its first node.
  void Place(const InitialState& s);
  void Collect(const Window& w, std::vector<Term>* out) const;
  void OnNodeMarginalised(int64_t t_ns);

  /// Moves the anchor to the oldest node when that changed.
  void UpdateAnchor(const Window& w);
  void ResetAnchor() { anchor_ = Anchor{}; }
  /// The anchor's residual block (after UpdateAnchor).
  Term AnchorTerm(const Window& w) const;
  /// Adds the anchor's position and yaw uncertainty to node n's covariance relative to it.
  void AddAnchorUncertainty(const Node& n, Mat6* rot_pos, Mat3* vel) const;

 private:
  struct Anchor {
    int64_t node_t_ns = kNoNode;
    Pose3 T;
    Mat6 abs_cov = Mat6::Zero();  ///< [δθ; δp]
    OwnedCost factor;
  };
  int64_t node_t_ns_ = kNoNode;
  OwnedCost pose_;                                 ///< tilt, on the pose block
  OwnedCost velocity_bias_;                        ///< on (velocity, bias)
  Anchor anchor_;
};

}  // namespace roamer::estimation
