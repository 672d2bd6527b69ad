#include "roamer/estimation/smoother.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <unordered_map>
#include <cmath>
#include <limits>
#include <set>

#include "roamer/core/time.h"
#include "roamer/estimation/imu_factor.h"
#include "roamer/estimation/imu_preintegration.h"
#include "roamer/estimation/initializer.h"
#include "roamer/estimation/marginalization.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/pose_prior_factor.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/estimation/smoother_status.h"
#include "roamer/estimation/standstill_detector.h"
#include "roamer/estimation/state_propagator.h"

namespace roamer::estimation {

namespace {

constexpr int64_t kNoNode = std::numeric_limits<int64_t>::min();

/// One node of the window. Parameter blocks live here (stable addresses: nodes are heap objects
/// that never move), so the marginalisation prior can refer to them by pointer.
struct Node {
  int64_t t_ns = 0;
  double pose[7] = {0, 0, 0, 0, 0, 0, 1};
  double vel[3] = {0, 0, 0};
  double bias[6] = {0, 0, 0, 0, 0, 0};
  bool grid = true;        ///< created by the grid (no measurement tied to its time)
  bool standstill = false;
  int lidar_refs = 0;      ///< LiDAR factors using this node's time
  /// Absolute pose covariance (rot_pos) computed when this node was the newest; the gauge
  /// uncertainty it carries is handed on when the node becomes the anchor.
  bool has_abs_cov = false;
  Mat6 abs_pose_cov = Mat6::Zero();

  Vec3 ba() const { return Vec3(bias[0], bias[1], bias[2]); }
  Vec3 bg() const { return Vec3(bias[3], bias[4], bias[5]); }
  Vec3 v() const { return Vec3(vel[0], vel[1], vel[2]); }
};

struct ImuEdge {
  int64_t t_end_ns = kNoNode;
  std::unique_ptr<ImuPreintegration> pre;
  std::unique_ptr<ceres::CostFunction> factor;
};

struct RadarEntry {
  RadarVelocityMeasurement m;
  int64_t node_t_ns = kNoNode;  ///< preceding node the factor is built on
  Vec3 bias_lin_a = Vec3::Zero(), bias_lin_g = Vec3::Zero();
  std::unique_ptr<ceres::CostFunction> factor;
  bool status_evaluated = false;  ///< test ratio taken (smoother_status.h)
};

struct LidarEntry {
  LidarOdometryMeasurement m;
  int64_t t0_ns = 0, t1_ns = 0;  ///< node times (= scan times, or snapped for kPerImu)
  bool withheld = false;
  std::unique_ptr<ceres::CostFunction> factor;
  bool status_evaluated = false;  ///< test ratio taken (smoother_status.h)
};

struct ZeroMotionEdge {
  int64_t t_end_ns = kNoNode;
  std::unique_ptr<ceres::CostFunction> factor;
};

/// The gauge anchor: the oldest node's position and yaw, held while it is the oldest (never
/// marginalised; the prior carries no gauge, marginalization.h). abs_cov is that node's absolute
/// pose covariance (rot_pos): the window's covariance is relative to the anchor, and the output
/// adds the anchor's position and yaw uncertainty back.
struct GaugeAnchor {
  int64_t node_t_ns = kNoNode;
  Pose3 T;
  Mat6 abs_cov = Mat6::Zero();
  std::unique_ptr<ceres::CostFunction> factor;
};

/// Priors placed at initialisation on the first node (marginalised with it).
struct InitialPriors {
  int64_t node_t_ns = kNoNode;
  std::unique_ptr<ceres::CostFunction> pose;           ///< on the pose block
  std::unique_ptr<ceres::CostFunction> velocity_bias;  ///< on (velocity, bias)
};

/// A buffered, not yet processed measurement.
struct Pending {
  bool is_lidar = false;
  LidarOdometryMeasurement lidar;
  RadarVelocityMeasurement radar;
};

/// The vehicle's IMU spec with the smoother's noise scales applied (what the estimator assumes).
ImuNoiseSpec ScaledImu(ImuNoiseSpec imu, const SmootherParams& p) {
  imu.gyro_noise_density *= p.gyro_noise_scale;
  imu.accel_noise_density *= p.accel_noise_scale;
  imu.gyro_random_walk *= p.imu_bias_walk_scale;
  imu.accel_random_walk *= p.imu_bias_walk_scale;
  return imu;
}

EstimatorState NodeState(const Node& n, double gravity) {
  EstimatorState s;
  s.stamp_ns = n.t_ns;
  s.T_world_imu = PoseFromBlock(n.pose);
  s.v_world_mps = n.v();
  s.accel_bias_mps2 = n.ba();
  s.gyro_bias_radps = n.bg();
  s.gravity_mps2 = gravity;
  return s;
}

}  // namespace

struct FixedLagSmoother::Impl {
  Impl(const SmootherParams& p, const VehicleParams& v)
      : params(p),
        vehicle(v),
        initializer(p.init),
        in_motion(p.init, v.T_imu_radar),
        standstill(p.standstill, p.UsesRadar()),
        propagator(ScaledImu(v.imu, p)),
        degradation(p.degradation) {
    vehicle.imu = ScaledImu(v.imu, p);
    noise.gyro_noise_density = vehicle.imu.gyro_noise_density;
    noise.accel_noise_density = vehicle.imu.accel_noise_density;
    noise.gyro_random_walk = vehicle.imu.gyro_random_walk;
    noise.accel_random_walk = vehicle.imu.accel_random_walk;
    imu_period_ns = SecondsToNs(1.0 / v.imu.rate_hz);
    huber_lidar = std::make_unique<ceres::HuberLoss>(p.lidar_huber_scale);
    huber_radar = std::make_unique<ceres::HuberLoss>(p.radar_huber_scale);
  }

  // ---- configuration
  SmootherParams params;
  VehicleParams vehicle;
  ImuNoiseParams noise;
  int64_t imu_period_ns = 2'500'000;
  PoseManifold pose_manifold;
  std::unique_ptr<ceres::LossFunction> huber_lidar, huber_radar;

  // ---- status
  bool initialised = false;
  std::optional<EstimatorState> pending_prior;
  double gravity = 9.80665;
  bool lidar_available = true;
  bool radar_available = true;
  bool lidar_degraded = false;
  bool restarted = false;
  std::vector<std::pair<int64_t, int64_t>> degraded_intervals;  ///< [since, until]
  SmootherCounters counters;
  StaticInitializer initializer;
  InMotionInitializer in_motion;
  bool in_motion_init = false;       ///< initialised in motion from radar (flag on the output)
  bool new_beam_for_init = false;    ///< a valid beam reached the in-motion initializer
  int64_t first_imu_ns = kNoNode;    ///< first valid IMU sample (in-motion delay)
  StandstillDetector standstill;
  StatePropagator propagator;
  StateCallback state_cb;
  SmoothedCallback smoothed_cb;
  std::optional<EstimatorState> latest_state, latest_smoothed;
  int64_t last_imu_ns = kNoNode;
  // ---- self-report and degradation (smoother_status.h, degradation.h)
  SmootherStatusTracker status;
  DegradationController degradation;

  // ---- window
  SmootherImuBuffer imu;
  std::map<int64_t, std::unique_ptr<Node>> nodes;
  std::map<int64_t, ImuEdge> imu_edges;  ///< keyed by start node time
  std::map<int64_t, ZeroMotionEdge> zero_motion;
  std::map<int64_t, std::unique_ptr<ceres::CostFunction>> zero_velocity;  ///< per standstill node
  std::vector<std::unique_ptr<RadarEntry>> radar;
  std::vector<std::unique_ptr<LidarEntry>> lidar;
  InitialPriors priors;
  GaugeAnchor anchor;
  std::unique_ptr<MarginalizationPrior> marg;
  std::multimap<int64_t, Pending> pending;
  int64_t next_grid_ns = kNoNode;
  int64_t init_stamp_ns = kNoNode;  ///< first node's time (measurements before it: no state)
  int64_t last_solve_ns = kNoNode;
  bool new_node_since_solve = false;
  // Covariance of the newest node after the last solve (rot, pos, vel order).
  Mat6 newest_pose_cov = Mat6::Identity() * 1e-2;
  Mat3 newest_vel_cov = Mat3::Identity() * 1e-2;

  // ------------------------------------------------------------------ helpers
  OutputMode CurrentMode() const {
    if (!initialised) return OutputMode::kInitialising;
    const bool l = params.UsesLidar() && lidar_available && !lidar_degraded;
    const bool r = params.UsesRadar() && radar_available;
    if (l && r) return OutputMode::kLRI;
    if (l) return OutputMode::kLI;
    if (r) return OutputMode::kRI;
    return OutputMode::kImuOnly;
  }

  uint32_t Flags() const {
    uint32_t f = 0;
    if (!nodes.empty() && nodes.rbegin()->second->standstill) f |= kFlagStandstill;
    if (params.UsesLidar() && !lidar_available) f |= kFlagLidarDropout;
    if (params.UsesLidar() && lidar_degraded) f |= kFlagLidarDegraded;
    if (params.UsesRadar() && !radar_available) f |= kFlagRadarDropout;
    if (restarted) f |= kFlagRestartedFromPrior;
    if (in_motion_init) f |= kFlagInMotionInit;
    // STATUS HOOK: what was fused in the last 0.5 s, behind, degraded.
    f |= status.FusedFlags(params.UsesLidar(), params.UsesRadar());
    if (degradation.behind()) f |= kFlagBehind;
    if (degradation.level() != DegradationLevel::kNominal) f |= kFlagEstimatorDegraded;
    return f;
  }

  int64_t OldestNs() const { return nodes.begin()->first; }
  int64_t NewestNs() const { return nodes.rbegin()->first; }

  /// The node at or before t (nullptr if t precedes the window).
  Node* NodeAtOrBefore(int64_t t) {
    auto it = nodes.upper_bound(t);
    if (it == nodes.begin()) return nullptr;
    return std::prev(it)->second.get();
  }

  bool InDegradedInterval(int64_t t) const {
    for (const auto& [a, b] : degraded_intervals) {
      if (t >= a && t <= b) return true;
    }
    return false;
  }

  bool InMarginalPrior(const Node* n) const {
    return marg && marg->Involves(n->pose);
  }

  /// Strapdown-propagates the state of node `from` to time t (initial guess of a new node).
  void PropagateGuess(const Node& from, int64_t t, Node* out) {
    StatePropagator p(vehicle.imu);
    EstimatorState s = NodeState(from, gravity);
    p.Reset(s);
    imu.Segments(from.t_ns, t, [&p](const Vec3& a, const Vec3& w, double dt) { p.Integrate(a, w, dt); });
    const EstimatorState r = p.state();
    PoseToBlock(r.T_world_imu, out->pose);
    for (int i = 0; i < 3; ++i) out->vel[i] = r.v_world_mps[i];
    std::copy(from.bias, from.bias + 6, out->bias);
  }

  Node* InsertNode(int64_t t, bool grid) {
    auto node = std::make_unique<Node>();
    node->t_ns = t;
    node->grid = grid;
    Node* prev = NodeAtOrBefore(t);
    if (prev != nullptr) {
      PropagateGuess(*prev, t, node.get());
    } else if (!nodes.empty()) {
      // Before the window's oldest node: not allowed (callers check); copy to stay finite.
      *node = *nodes.begin()->second;
      node->t_ns = t;
    }
    node->standstill = standstill.IsStill(t);
    if (node->standstill) ++counters.standstill_nodes;
    Node* raw = node.get();
    nodes[t] = std::move(node);
    ++counters.nodes_created;
    degradation.OnNode();  // DEGRADATION HOOK: counts towards the next solve
    new_node_since_solve = true;
    return raw;
  }

  void RemoveNode(int64_t t) {
    imu_edges.erase(t);
    zero_motion.erase(t);
    zero_velocity.erase(t);
    nodes.erase(t);
    // Edges ending at t are rebuilt by RefreshFactors (t_end mismatch).
  }

  /// The node a LiDAR scan time is tied to: an existing node at t, a new node at t (replacing a
  /// free grid node closer than min_node_gap_s), or for kPerImu the nearest node.
  Node* EnsureNodeAt(int64_t t) {
    auto it = nodes.find(t);
    if (it != nodes.end()) return it->second.get();
    if (params.node_policy == NodePolicy::kPerImu) {
      auto hi = nodes.lower_bound(t);
      if (hi == nodes.end()) return std::prev(hi)->second.get();
      if (hi == nodes.begin()) return hi->second.get();
      auto lo = std::prev(hi);
      return (t - lo->first <= hi->first - t) ? lo->second.get() : hi->second.get();
    }
    const int64_t gap = SecondsToNs(params.min_node_gap_s);
    auto hi = nodes.lower_bound(t);
    for (auto cand : {hi, hi == nodes.begin() ? nodes.end() : std::prev(hi)}) {
      if (cand == nodes.end()) continue;
      Node* n = cand->second.get();
      if (std::llabs(n->t_ns - t) <= gap && n->grid && n->lidar_refs == 0 &&
          n->t_ns != OldestNs() && !InMarginalPrior(n)) {
        RemoveNode(n->t_ns);
        break;
      }
    }
    return InsertNode(t, /*grid=*/false);
  }

  // ------------------------------------------------------------------ measurements
  void ProcessLidar(const LidarOdometryMeasurement& m) {
    if (!params.UsesLidar()) {
      ++counters.lidar_withheld;
      return;
    }
    if (m.stamp_prev_ns < init_stamp_ns) {
      ++counters.before_init_dropped;
      return;
    }
    if (m.stamp_prev_ns < OldestNs()) {
      ++counters.lidar_too_old_dropped;
      status.On(SmootherStatusTracker::kLidar, SmootherStatusTracker::kTooLate);  // STATUS HOOK
      return;
    }
    if (InDegradedInterval(m.stamp_ns) || (lidar_degraded && m.stamp_ns >= DegradedSince())) {
      ++counters.lidar_withheld;
      return;
    }
    // One odometry source relates each interval once: a factor overlapping one already in the
    // window (a second LiDAR bridge, or a replayed duplicate) would count the same motion twice
    // or contradict it. The first one fused is kept; consecutive scans only share an end point.
    for (const auto& l : lidar) {
      if (m.stamp_prev_ns < l->m.stamp_ns && l->m.stamp_prev_ns < m.stamp_ns) {
        ++counters.lidar_dropped_overlap;
        return;
      }
    }
    if (m.stamp_ns < NewestNs()) ++counters.lidar_late_inserted;
    Node* n0 = EnsureNodeAt(m.stamp_prev_ns);
    Node* n1 = EnsureNodeAt(m.stamp_ns);
    if (n0 == n1) {  // kPerImu snapping both ends to one node: nothing to relate
      ++counters.lidar_invalid;
      return;
    }
    auto e = std::make_unique<LidarEntry>();
    e->m = m;
    e->t0_ns = n0->t_ns;
    e->t1_ns = n1->t_ns;
    e->factor = MakeLidarFactor(m.T_prev_curr, m.covariance * params.lidar_cov_scale);
    if (!e->factor) {  // covariance not SPD
      ++counters.lidar_invalid;
      return;
    }
    ++n0->lidar_refs;
    ++n1->lidar_refs;
    lidar.push_back(std::move(e));
    ++counters.lidar_used;
  }

  int64_t DegradedSince() const {
    return degraded_intervals.empty() ? kNoNode : degraded_intervals.back().first;
  }

  void ProcessRadar(const RadarVelocityMeasurement& m) {
    standstill.AddRadar(m);
    if (!params.UsesRadar()) return;
    if (m.stamp_ns < init_stamp_ns) {
      ++counters.before_init_dropped;
      return;
    }
    if (m.stamp_ns < OldestNs()) {
      ++counters.radar_too_old_dropped;
      status.On(SmootherStatusTracker::kRadar, SmootherStatusTracker::kTooLate);  // STATUS HOOK
      return;
    }
    if (!degradation.KeepRadarBeam()) {  // DEGRADATION HOOK: level 3 decimates beams
      ++counters.radar_decimated;
      status.On(SmootherStatusTracker::kRadar, SmootherStatusTracker::kDecimated);
      return;
    }
    if (m.stamp_ns < NewestNs()) ++counters.radar_late_inserted;
    auto e = std::make_unique<RadarEntry>();
    e->m = m;
    radar.push_back(std::move(e));
    ++counters.radar_used;
  }

  void ProcessPending(int64_t up_to_ns) {
    while (!pending.empty() && pending.begin()->first <= up_to_ns) {
      Pending p = std::move(pending.begin()->second);
      pending.erase(pending.begin());
      if (!initialised) {
        if (!p.is_lidar && p.radar.valid && InMotionEnabled()) {
          in_motion.AddRadar(p.radar);
          new_beam_for_init = true;
        }
        ++counters.before_init_dropped;
        continue;
      }
      if (p.is_lidar) {
        ProcessLidar(p.lidar);
      } else {
        ProcessRadar(p.radar);
      }
    }
  }

  // ------------------------------------------------------------------ factors
  /// Brings every derived factor up to date with the current node set and bias estimates.
  void RefreshFactors() {
    // IMU edges between consecutive nodes.
    for (auto it = imu_edges.begin(); it != imu_edges.end();) {
      auto nit = nodes.find(it->first);
      if (nit == nodes.end() || std::next(nit) == nodes.end()) {
        it = imu_edges.erase(it);
      } else {
        ++it;
      }
    }
    for (auto it = nodes.begin(); it != nodes.end() && std::next(it) != nodes.end(); ++it) {
      const Node& a = *it->second;
      const Node& b = *std::next(it)->second;
      ImuEdge& e = imu_edges[a.t_ns];
      if (e.t_end_ns != b.t_ns || !e.pre) {
        e.t_end_ns = b.t_ns;
        e.pre = std::make_unique<ImuPreintegration>(a.ba(), a.bg(), noise);
        ImuPreintegration* pre = e.pre.get();
        imu.Segments(a.t_ns, b.t_ns,
                     [pre](const Vec3& acc, const Vec3& w, double dt) { pre->Integrate(acc, w, dt); });
        e.factor = std::make_unique<ImuFactor>(pre, gravity);
      } else if (e.pre->ShouldRepropagate(a.ba(), a.bg(), params.repropagate_accel_bias_mps2,
                                          params.repropagate_gyro_bias_radps)) {
        e.pre->Repropagate(a.ba(), a.bg());
        ++counters.repropagations;
      }
    }
    // Standstill: zero velocity on each still node, zero motion between consecutive still nodes.
    for (auto it = zero_velocity.begin(); it != zero_velocity.end();) {
      it = nodes.count(it->first) ? std::next(it) : zero_velocity.erase(it);
    }
    for (auto it = zero_motion.begin(); it != zero_motion.end();) {
      it = nodes.count(it->first) ? std::next(it) : zero_motion.erase(it);
    }
    for (auto it = nodes.begin(); it != nodes.end(); ++it) {
      const Node& a = *it->second;
      if (!a.standstill) continue;
      if (!zero_velocity.count(a.t_ns)) {
        zero_velocity[a.t_ns] = MakeZeroVelocityFactor(params.standstill.zero_velocity_sigma_mps);
      }
      auto nx = std::next(it);
      if (nx == nodes.end() || !nx->second->standstill) {
        zero_motion.erase(a.t_ns);
        continue;
      }
      ZeroMotionEdge& z = zero_motion[a.t_ns];
      if (z.t_end_ns != nx->first) {
        z.t_end_ns = nx->first;
        Mat6 cov = Mat6::Zero();
        cov.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(params.standstill.zero_motion_sigma_rad, 2));
        cov.bottomRightCorner<3, 3>().diagonal().setConstant(std::pow(params.standstill.zero_motion_sigma_m, 2));
        z.factor = MakeLidarFactor(Pose3::Identity(), cov);
      }
    }
    // Radar: on the preceding node through the partial preintegration to the beam time.
    for (auto& r : radar) {
      Node* n = NodeAtOrBefore(r->m.stamp_ns);
      if (n == nullptr) {
        r->factor.reset();
        continue;
      }
      const bool bias_moved = (n->ba() - r->bias_lin_a).norm() > params.repropagate_accel_bias_mps2 ||
                              (n->bg() - r->bias_lin_g).norm() > params.repropagate_gyro_bias_radps;
      if (r->factor && r->node_t_ns == n->t_ns && !bias_moved) continue;
      r->node_t_ns = n->t_ns;
      r->bias_lin_a = n->ba();
      r->bias_lin_g = n->bg();
      ImuPreintegration pre(n->ba(), n->bg(), noise);
      imu.Segments(n->t_ns, r->m.stamp_ns,
                   [&pre](const Vec3& acc, const Vec3& w, double dt) { pre.Integrate(acc, w, dt); });
      const ImuPartialDelta partial = ImuPartialDelta::From(pre);
      Vec3 acc_t = Vec3::Zero(), gyro_t = Vec3::Zero();
      imu.Interpolate(r->m.stamp_ns, &acc_t, &gyro_t);
      r->factor = MakeRadarFactor(params.radar_factor, partial, gyro_t, vehicle.T_imu_radar, r->m,
                                  params.radar_sigma_mps, gravity);
    }
  }

  /// Test ratio of each radar beam and LiDAR scan entering its first solve, at the nodes' values
  /// before that solve (smoother_status.h).
  void EvaluateNewMeasurements() {
    for (auto& r : radar) {
      if (r->status_evaluated || !r->factor) continue;
      r->status_evaluated = true;
      Node* n = nodes.at(r->node_t_ns).get();
      status.OnEvaluated(SmootherStatusTracker::kRadar, r->m.stamp_ns,
                         WhitenedResidualNorm(*r->factor, {n->pose, n->vel, n->bias}));
    }
    for (auto& l : lidar) {
      if (l->status_evaluated || l->withheld || !l->factor) continue;
      l->status_evaluated = true;
      status.OnEvaluated(SmootherStatusTracker::kLidar, l->m.stamp_ns,
                         WhitenedResidualNorm(*l->factor, {nodes.at(l->t0_ns)->pose, nodes.at(l->t1_ns)->pose}));
    }
  }

  // ------------------------------------------------------------------ problem
  struct BlockRef {
    ceres::CostFunction* cost;
    ceres::LossFunction* loss;
    double huber_scale;  ///< of `loss` (≤ 0: none), for the marginalisation's fresh copy
    std::vector<double*> blocks;
    int64_t owner_t_ns;  ///< node the term is attached to for marginalisation (kNoNode: none)
  };

  /// Every term of the current window, with the node times it touches.
  std::vector<BlockRef> CollectTerms() {
    std::vector<BlockRef> terms;
    for (auto& [t, e] : imu_edges) {
      Node* a = nodes.at(t).get();
      Node* b = nodes.at(e.t_end_ns).get();
      terms.push_back({e.factor.get(), nullptr, 0.0, {a->pose, a->vel, a->bias, b->pose, b->vel, b->bias}, t});
    }
    for (auto& l : lidar) {
      if (l->withheld) continue;
      Node* a = nodes.at(l->t0_ns).get();
      Node* b = nodes.at(l->t1_ns).get();
      terms.push_back({l->factor.get(), huber_lidar.get(), params.lidar_huber_scale, {a->pose, b->pose}, l->t0_ns});
    }
    for (auto& r : radar) {
      if (!r->factor) continue;
      Node* n = nodes.at(r->node_t_ns).get();
      terms.push_back({r->factor.get(), huber_radar.get(), params.radar_huber_scale, {n->pose, n->vel, n->bias}, r->node_t_ns});
    }
    for (auto& [t, f] : zero_velocity) {
      terms.push_back({f.get(), nullptr, 0.0, {nodes.at(t)->vel}, t});
    }
    for (auto& [t, z] : zero_motion) {
      if (!z.factor) continue;
      terms.push_back({z.factor.get(), nullptr, 0.0, {nodes.at(t)->pose, nodes.at(z.t_end_ns)->pose}, t});
    }
    if (priors.node_t_ns != kNoNode && nodes.count(priors.node_t_ns)) {
      Node* n = nodes.at(priors.node_t_ns).get();
      if (priors.pose) terms.push_back({priors.pose.get(), nullptr, 0.0, {n->pose}, n->t_ns});
      if (priors.velocity_bias) {
        terms.push_back({priors.velocity_bias.get(), nullptr, 0.0, {n->vel, n->bias}, n->t_ns});
      }
    }
    return terms;
  }

  // ------------------------------------------------------------------ marginalisation
  void MarginaliseOld() {
    const int64_t lag_ns = SecondsToNs(params.lag_s);
    while (nodes.size() > 2 && NewestNs() - OldestNs() > lag_ns) {
      RefreshFactors();
      Node* old = nodes.begin()->second.get();
      std::set<const double*> drop = {old->pose, old->vel, old->bias};
      auto info = std::make_unique<MarginalizationPrior>();
      if (marg) info->AddPrevious(*marg, drop);
      for (auto& term : CollectTerms()) {
        bool touches = false;
        for (double* b : term.blocks) touches |= drop.count(b) > 0;
        if (touches) info->AddTerm(term.cost, term.huber_scale, term.blocks, drop);
      }
      if (info->Marginalise()) {
        marg = std::move(info);
      } else {
        // The factor library refused (e.g. non-finite terms). The previous prior refers to the
        // old node's blocks, which are freed below, so it cannot be kept: the window goes on
        // without a prior (its information is lost; the anchor still holds the gauge); counted.
        marg.reset();
        ++counters.marginalisation_failures;
      }
      const int64_t t = old->t_ns;
      // Drop the old node's terms.
      radar.erase(std::remove_if(radar.begin(), radar.end(),
                                 [t](const std::unique_ptr<RadarEntry>& r) {
                                   return r->node_t_ns == t || r->m.stamp_ns < t;
                                 }),
                  radar.end());
      for (auto& l : lidar) {
        if (l->t0_ns == t || l->t1_ns == t) {
          if (nodes.count(l->t0_ns)) --nodes.at(l->t0_ns)->lidar_refs;
          if (nodes.count(l->t1_ns)) --nodes.at(l->t1_ns)->lidar_refs;
        }
      }
      lidar.erase(std::remove_if(lidar.begin(), lidar.end(),
                                 [t](const std::unique_ptr<LidarEntry>& l) {
                                   return l->t0_ns == t || l->t1_ns == t;
                                 }),
                  lidar.end());
      if (priors.node_t_ns == t) priors = InitialPriors{};
      RemoveNode(t);
      ++counters.nodes_marginalised;
      imu.TrimBefore(OldestNs());
    }
  }

  // ------------------------------------------------------------------ gauge
  /// Moves the anchor to the oldest node when that changed (after a marginalisation), at the
  /// node's current position and yaw, taking over its absolute covariance.
  void UpdateAnchor() {
    Node* oldest = nodes.begin()->second.get();
    if (anchor.node_t_ns == oldest->t_ns && anchor.factor) return;
    anchor.node_t_ns = oldest->t_ns;
    anchor.T = PoseFromBlock(oldest->pose);
    // A node that was never the newest at a solve (a LiDAR node inserted behind it, the per-IMU
    // policy) has no covariance of its own: take the nearest younger node's, which is larger.
    for (auto& [t, node] : nodes) {
      if (node->has_abs_cov) {
        anchor.abs_cov = node->abs_pose_cov;
        break;
      }
    }
    anchor.factor = MakeGaugeAnchorFactor(anchor.T);
  }

  /// Adds the anchor's position and yaw uncertainty to a covariance relative to the anchor:
  /// δψ = e_zᵀ R_a δθ_a moves node n by δθ_n = R_nᵀ e_z δψ, δp_n = δp_a + δψ e_z × (p_n − p_a),
  /// δv_n = δψ e_z × v_n.
  void AddAnchorUncertainty(const Node& n, Mat6* rot_pos, Mat3* vel) const {
    const Vec3 ez(0, 0, 1);
    const Pose3 T = PoseFromBlock(n.pose);
    Eigen::Matrix<double, 1, 3> yaw_row = ez.transpose() * anchor.T.R;  // δψ from δθ_a (body)
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();  // [δθ_a; δp_a] → [δθ_n; δp_n]
    M.topLeftCorner<3, 3>() = (T.R.transpose() * ez) * yaw_row;
    M.bottomLeftCorner<3, 3>() = ez.cross(T.p - anchor.T.p) * yaw_row;
    M.bottomRightCorner<3, 3>().setIdentity();
    *rot_pos += M * anchor.abs_cov * M.transpose();
    const double var_yaw = yaw_row * anchor.abs_cov.topLeftCorner<3, 3>() * yaw_row.transpose();
    const Vec3 dv = ez.cross(n.v());
    *vel += var_yaw * dv * dv.transpose();
  }

  // ------------------------------------------------------------------ solve
  void Solve() {
    const auto t_start = std::chrono::steady_clock::now();
    RefreshFactors();
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (auto& [t, n] : nodes) {
      problem.AddParameterBlock(n->pose, 7, &pose_manifold);
      problem.AddParameterBlock(n->vel, 3);
      problem.AddParameterBlock(n->bias, 6);
    }
    UpdateAnchor();
    problem.AddResidualBlock(anchor.factor.get(), nullptr, nodes.begin()->second->pose);
    int blocks = 1;
    EvaluateNewMeasurements();  // STATUS HOOK: test ratios before the measurements are fused
    const std::vector<BlockRef> terms = CollectTerms();  // the solve's, reused by the covariance
    for (const auto& term : terms) {
      problem.AddResidualBlock(term.cost, term.loss, term.blocks);
      ++blocks;
    }
    if (marg) {
      problem.AddResidualBlock(marg->factor(), nullptr, marg->blocks());
      ++blocks;
    }
    ceres::Solver::Options so;
    so.max_num_iterations = degradation.Iterations(params.max_iterations);  // DEGRADATION HOOK
    so.num_threads = 1;
    so.minimizer_progress_to_stdout = false;
    so.logging_type = ceres::SILENT;
    switch (params.linear_solver) {
      case LinearSolver::kDenseSchur: so.linear_solver_type = ceres::DENSE_SCHUR; break;
      case LinearSolver::kSparseNormalCholesky:
        so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
        break;
      case LinearSolver::kDenseQr: so.linear_solver_type = ceres::DENSE_QR; break;
    }
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.initial_trust_region_radius = params.initial_trust_region_radius;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    ++counters.solves;
    if (!summary.IsSolutionUsable()) ++counters.solve_failures;

    Node* newest = nodes.rbegin()->second.get();
    const auto t_cov = std::chrono::steady_clock::now();
    if (params.compute_covariance) {
      ComputeNewestCovariance(newest, terms);
    }
    const auto t_end = std::chrono::steady_clock::now();
    const double solve_s = std::chrono::duration<double>(t_end - t_start).count();
    counters.last_covariance_time_s = std::chrono::duration<double>(t_end - t_cov).count();
    counters.last_solve_time_s = solve_s;
    counters.max_solve_time_s = std::max(counters.max_solve_time_s, solve_s);
    counters.total_solve_time_s += solve_s;
    // STATUS / DEGRADATION HOOK: the solve's time and iterations.
    status.OnSolve(solve_s, static_cast<int>(summary.iterations.size()));
    degradation.OnSolveTime(solve_s);
    degradation.OnSolve();
    last_solve_ns = newest->t_ns;
    new_node_since_solve = false;

    EstimatorState s = NodeState(*newest, gravity);
    s.pose_covariance_rot_pos = newest_pose_cov;
    s.velocity_covariance_world = newest_vel_cov;
    Vec3 acc = Vec3::Zero(), w = Vec3::Zero();
    imu.Interpolate(newest->t_ns, &acc, &w);
    s.omega_imu_radps = w - s.gyro_bias_radps;
    s.mode = CurrentMode();
    s.flags = Flags() | kFlagSmoothed;
    latest_smoothed = s;
    if (smoothed_cb) {
      SmoothedOutput out;
      out.state = s;
      out.solve_time_s = solve_s;
      out.iterations = static_cast<int>(summary.iterations.size());
      out.converged = summary.termination_type == ceres::CONVERGENCE;
      out.initial_cost = summary.initial_cost;
      out.final_cost = summary.final_cost;
      out.nodes = static_cast<int>(nodes.size());
      out.residual_blocks = blocks;
      smoothed_cb(out);
    }
    // Re-base the IMU-rate output on the newest node and catch up to the newest sample.
    s.flags &= ~kFlagSmoothed;
    propagator.Reset(s);
    imu.Segments(newest->t_ns, imu.back_ns(),
                 [this](const Vec3& a, const Vec3& g, double dt) { propagator.Integrate(a, g, dt); });
    propagator.set_stamp(imu.back_ns());
  }

  /// Marginal covariance of the newest node's pose and velocity from the window's information
  /// H = JᵀJ at the solution (loss-corrected as Ceres does), by block elimination in time order:
  /// each term's Jacobian is split into per-node 15-column blocks ([δp δθ | δv | δb], tangent),
  /// H is kept as 15×15 blocks per connected node pair, and nodes are eliminated oldest first,
  /// H_ab −= H_kaᵀ H_kk⁻¹ H_kb over the later neighbours a, b of node k. The graph is nearly a
  /// chain (IMU between neighbours, LiDAR between consecutive scan nodes, the priors on the oldest),
  /// so this costs a few 15×15 products per node, against a sparse JᵀJ and Cholesky of the whole
  /// window before (measured: 0.58 ms of a 2.05 ms update). What is left of the newest node is its
  /// information; the pose/velocity part of its inverse is the marginal covariance (relative to
  /// the anchor; AddAnchorUncertainty adds the gauge back).
  void ComputeNewestCovariance(Node* n, const std::vector<BlockRef>& terms) {
    using Mat15 = Eigen::Matrix<double, 15, 15>;
    std::unordered_map<const double*, std::pair<int, int>> where;  // block → (node index, column)
    std::vector<Node*> order;
    for (auto& [t, node] : nodes) {
      const int k = static_cast<int>(order.size());
      where[node->pose] = {k, 0};
      where[node->vel] = {k, 6};
      where[node->bias] = {k, 9};
      order.push_back(node.get());
    }
    const int N = static_cast<int>(order.size());
    if (N == 0 || order.back() != n) return;
    std::map<std::pair<int, int>, Mat15> H;  // (a ≤ b)
    auto add_term = [&](const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                        const std::vector<double*>& blocks) -> bool {
      const int m = cost->num_residuals();
      const auto& sizes = cost->parameter_block_sizes();
      std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jb(blocks.size());
      std::vector<double*> jp(blocks.size());
      for (size_t i = 0; i < blocks.size(); ++i) {
        Jb[i].setZero(m, sizes[i]);
        jp[i] = Jb[i].data();
      }
      Eigen::VectorXd r(m);
      std::vector<const double*> xp(blocks.begin(), blocks.end());
      if (!cost->Evaluate(xp.data(), r.data(), jp.data())) return false;
      // Per-node Jacobians (a node may appear through several of its blocks).
      std::map<int, Eigen::Matrix<double, Eigen::Dynamic, 15>> Jn;
      std::vector<int> node_of(blocks.size());
      for (size_t i = 0; i < blocks.size(); ++i) {
        const auto it = where.find(blocks[i]);
        if (it == where.end()) return false;
        node_of[i] = it->second.first;
      }
      for (size_t i = 0; i < blocks.size(); ++i) {
        const int tan = sizes[i] == kPoseAmbientSize ? kPoseTangentSize : sizes[i];
        auto& Ji = Jn[node_of[i]];
        if (Ji.rows() == 0) Ji.setZero(m, 15);
        Ji.middleCols(where[blocks[i]].second, tan) += Jb[i].leftCols(tan);
      }
      if (loss != nullptr) {
        // The corrector is linear in J's columns for a given r, so it applies per node block;
        // only J is needed here (each call gets its own copy of r).
        for (auto& [k, Jk] : Jn) {
          Eigen::VectorXd rk = r;
          Eigen::MatrixXd Jd = Jk;
          ApplyLossCorrection(*loss, &rk, &Jd);
          Jk = Jd;
        }
      }
      for (auto ia = Jn.begin(); ia != Jn.end(); ++ia) {
        for (auto ib = ia; ib != Jn.end(); ++ib) {
          auto [it, fresh] = H.try_emplace({ia->first, ib->first});
          if (fresh) it->second.setZero();
          it->second.noalias() += ia->second.transpose() * ib->second;
        }
      }
      return true;
    };
    for (const auto& term : terms) {
      if (!add_term(term.cost, term.loss, term.blocks)) return;  // keep the previous covariance
    }
    if (marg && !add_term(marg->factor(), nullptr, marg->blocks())) return;
    if (anchor.factor && !add_term(anchor.factor.get(), nullptr, {order.front()->pose})) return;
    // Eliminate the older nodes.
    for (int k = 0; k + 1 < N; ++k) {
      auto kk = H.find({k, k});
      if (kk == H.end()) return;
      const Eigen::LLT<Mat15> llt(kk->second);
      if (llt.info() != Eigen::Success) return;
      std::vector<std::pair<int, Mat15>> nb;  // later neighbours: (index, H_k,index)
      for (auto it = H.lower_bound({k, k + 1}); it != H.end() && it->first.first == k; ++it)
        nb.push_back({it->first.second, it->second});
      std::vector<Mat15> S_inv_Hkb(nb.size());
      for (size_t j = 0; j < nb.size(); ++j) S_inv_Hkb[j] = llt.solve(nb[j].second);
      for (size_t i = 0; i < nb.size(); ++i) {
        for (size_t j = i; j < nb.size(); ++j) {
          const int a = nb[i].first, b = nb[j].first;  // a ≤ b (map order)
          auto [it, fresh] = H.try_emplace({a, b});
          if (fresh) it->second.setZero();
          it->second.noalias() -= nb[i].second.transpose() * S_inv_Hkb[j];
        }
      }
      H.erase(H.lower_bound({k, k}), H.lower_bound({k + 1, 0}));
    }
    auto nn = H.find({N - 1, N - 1});
    if (nn == H.end()) return;
    const Mat15 info = 0.5 * (nn->second + nn->second.transpose());
    const Eigen::LLT<Mat15> llt(info);
    if (llt.info() != Eigen::Success) return;
    const Mat15 cov = llt.solve(Mat15::Identity());
    if (!cov.allFinite()) return;
    // cov over [δp; δθ; δv; δb] → rot_pos ordering.
    Mat6 rot_pos;
    rot_pos.topLeftCorner<3, 3>() = cov.block<3, 3>(3, 3);
    rot_pos.bottomRightCorner<3, 3>() = cov.block<3, 3>(0, 0);
    rot_pos.topRightCorner<3, 3>() = cov.block<3, 3>(3, 0);
    rot_pos.bottomLeftCorner<3, 3>() = cov.block<3, 3>(0, 3);
    Mat3 vel_cov = cov.block<3, 3>(6, 6);
    AddAnchorUncertainty(*n, &rot_pos, &vel_cov);
    newest_pose_cov = rot_pos;
    newest_vel_cov = vel_cov;
    n->abs_pose_cov = rot_pos;
    n->has_abs_cov = true;
  }

  // ------------------------------------------------------------------ initialisation
  void StartAt(int64_t t, const Pose3& T, const Vec3& v, const Vec3& ba, const Vec3& bg,
               const Mat6& pose_cov_p_theta, const Mat3& vel_cov,
               const Eigen::Matrix<double, 6, 6>& bias_cov, bool standstill_start) {
    auto node = std::make_unique<Node>();
    node->t_ns = t;
    node->grid = true;
    PoseToBlock(T, node->pose);
    for (int i = 0; i < 3; ++i) {
      node->vel[i] = v[i];
      node->bias[i] = ba[i];
      node->bias[3 + i] = bg[i];
    }
    node->standstill = standstill_start && standstill.IsStill(t);
    priors.node_t_ns = t;
    // Tilt only: position and yaw are the gauge, held by the anchor (a prior on them would be
    // marginalised into the window's prior and fight the anchor).
    priors.pose = MakeTiltPriorFactor(
        T.R, TiltPriorFactor::WorldTiltCovariance(T.R, pose_cov_p_theta.bottomRightCorner<3, 3>()));
    Eigen::Matrix<double, 9, 9> vb_cov = Eigen::Matrix<double, 9, 9>::Zero();
    vb_cov.topLeftCorner<3, 3>() = WithoutYawDirection(vel_cov, v);  // prior only; output keeps vel_cov
    vb_cov.bottomRightCorner<6, 6>() = bias_cov;
    priors.velocity_bias = MakeVelocityBiasPriorFactor(v, ba, bg, vb_cov);
    nodes[t] = std::move(node);
    ++counters.nodes_created;
    next_grid_ns = t + SecondsToNs(params.node_period_s);
    init_stamp_ns = t;
    initialised = true;
    // Output covariance until the first solve.
    newest_pose_cov.setZero();
    newest_pose_cov.topLeftCorner<3, 3>() = pose_cov_p_theta.bottomRightCorner<3, 3>();
    newest_pose_cov.bottomRightCorner<3, 3>() = pose_cov_p_theta.topLeftCorner<3, 3>();
    newest_vel_cov = vel_cov;
    Node* first = nodes.begin()->second.get();
    first->abs_pose_cov = newest_pose_cov;
    first->has_abs_cov = true;
    anchor = GaugeAnchor{};
    EstimatorState s = NodeState(*first, gravity);
    s.pose_covariance_rot_pos = newest_pose_cov;
    s.velocity_covariance_world = newest_vel_cov;
    s.mode = CurrentMode();
    propagator.Reset(s);
  }

  void InitialiseStatic(const InitialEstimate& e) {
    gravity = e.gravity_mps2;
    Mat6 pc = Mat6::Zero();  // tangent [δp; δθ]
    pc.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(params.prior_position_sigma_m, 2));
    pc(3, 3) = pc(4, 4) = std::pow(params.prior_roll_pitch_sigma_rad, 2);
    pc(5, 5) = std::pow(params.prior_yaw_sigma_rad, 2);
    const Mat3 vc = Mat3::Identity() * std::pow(params.prior_velocity_sigma_mps, 2);
    Eigen::Matrix<double, 6, 6> bc = Eigen::Matrix<double, 6, 6>::Zero();
    bc.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(params.prior_accel_bias_sigma_mps2, 2));
    bc.bottomRightCorner<3, 3>().diagonal().setConstant(std::pow(params.prior_gyro_bias_sigma_radps, 2));
    Pose3 T;
    T.R = e.R_world_imu;
    StartAt(e.stamp_ns, T, Vec3::Zero(), Vec3::Zero(), e.gyro_bias_radps, pc, vc, bc, true);
  }

  bool InMotionEnabled() const { return params.UsesRadar() && params.init.in_motion.enabled; }

  /// A world-velocity prior constrains yaw through e_z × v (turning the world by δψ moves v by
  /// δψ e_z × v), which would put gauge information into the window's prior and fight the anchor.
  /// Removes it: the variance along the horizontal direction perpendicular to v grows by (10 m/s)².
  static Mat3 WithoutYawDirection(const Mat3& vel_cov_world, const Vec3& v_world) {
    const Vec3 u = Vec3(0, 0, 1).cross(v_world);
    if (u.norm() < 0.1) return vel_cov_world;  // (nearly) at rest: no yaw information
    const Vec3 n = u.normalized();
    return vel_cov_world + 100.0 * n * n.transpose();
  }

  void InitialiseInMotion(const InMotionEstimate& e) {
    const InMotionInitParams& P = params.init.in_motion;
    gravity = P.gravity_mps2;
    Pose3 T;
    T.R = e.R_world_imu;
    Mat6 pc = Mat6::Zero();  // tangent [δp; δθ]: a new frame, position and yaw 0 by definition
    pc.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(params.prior_position_sigma_m, 2));
    pc(3, 3) = pc(4, 4) = std::pow(P.tilt_sigma_rad, 2);
    pc(5, 5) = std::pow(params.prior_yaw_sigma_rad, 2);
    const Mat3 vc_imu = e.v_cov_imu + Mat3::Identity() * std::pow(P.velocity_sigma_mps, 2);
    const Vec3 v_world = e.R_world_imu * e.v_imu_mps;
    const Mat3 vc = e.R_world_imu * vc_imu * e.R_world_imu.transpose();
    Eigen::Matrix<double, 6, 6> bc = Eigen::Matrix<double, 6, 6>::Zero();
    bc.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(params.prior_accel_bias_sigma_mps2, 2));
    bc.bottomRightCorner<3, 3>().diagonal().setConstant(std::pow(P.gyro_bias_sigma_radps, 2));
    in_motion_init = true;
    StartAt(e.stamp_ns, T, v_world, Vec3::Zero(), Vec3::Zero(), pc, vc, bc, false);
  }

  bool InitialiseFromPrior(const EstimatorState& prior) {
    // The node goes on the first buffered IMU sample at or after the prior's stamp.
    int64_t t = prior.stamp_ns;
    EstimatorState p = prior;
    if (imu.empty() || imu.back_ns() < prior.stamp_ns) return false;  // wait for IMU
    if (imu.front_ns() > prior.stamp_ns) {
      t = imu.front_ns();
      const double gap_s = NsToSeconds(t - prior.stamp_ns);
      p.T_world_imu.p += prior.v_world_mps * gap_s;
      p.pose_covariance_rot_pos.bottomRightCorner<3, 3>() +=
          Mat3::Identity() * std::pow(prior.v_world_mps.norm() * gap_s + 0.5 * 3.0 * gap_s * gap_s, 2);
      p.velocity_covariance_world += Mat3::Identity() * std::pow(3.0 * gap_s, 2);  // ≤ 3 m/s² unknown
    }
    gravity = prior.gravity_mps2;
    const double k = params.restart_covariance_inflation;
    Mat6 pc;  // rot_pos → [δp; δθ]
    const Mat6& rp = p.pose_covariance_rot_pos;
    pc.topLeftCorner<3, 3>() = rp.bottomRightCorner<3, 3>();
    pc.bottomRightCorner<3, 3>() = rp.topLeftCorner<3, 3>();
    pc.topRightCorner<3, 3>() = rp.bottomLeftCorner<3, 3>();
    pc.bottomLeftCorner<3, 3>() = rp.topRightCorner<3, 3>();
    pc *= k;
    // Floors so a (too) confident prior cannot lock the restart.
    for (int i = 0; i < 3; ++i) pc(i, i) = std::max(pc(i, i), 1e-4);
    for (int i = 3; i < 6; ++i) pc(i, i) = std::max(pc(i, i), 1e-6);
    Mat3 vc = p.velocity_covariance_world * k;
    for (int i = 0; i < 3; ++i) vc(i, i) = std::max(vc(i, i), 1e-4);
    Eigen::Matrix<double, 6, 6> bc = Eigen::Matrix<double, 6, 6>::Zero();
    bc.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(params.prior_accel_bias_sigma_mps2, 2));
    bc.bottomRightCorner<3, 3>().diagonal().setConstant(std::pow(10 * params.prior_gyro_bias_sigma_radps, 2));
    restarted = true;
    StartAt(t, p.T_world_imu, p.v_world_mps, p.accel_bias_mps2, p.gyro_bias_radps, pc, vc, bc, false);
    return true;
  }

  bool AllowSolve() {
    const uint64_t before = degradation.skipped_solves();
    const bool allowed = degradation.AllowSolve();
    if (degradation.skipped_solves() != before) {
      ++counters.solves_skipped;
      status.OnSkippedSolve();
    }
    return allowed;
  }

  // ------------------------------------------------------------------ IMU clock
  void OnImu(const ImuSample& s) {
    ++counters.imu_received;
    if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) {
      ++counters.imu_dropped_invalid;
      status.OnImu(s.stamp_ns, false);  // STATUS HOOK
      return;
    }
    if (last_imu_ns != kNoNode && s.stamp_ns <= last_imu_ns) {
      ++counters.imu_dropped_out_of_order;
      status.OnImu(s.stamp_ns, false);  // STATUS HOOK
      return;
    }
    // A clipped axis reads the range limit, not the motion: kept out of the preintegration (the
    // next good sample then spans the interval, as across any missing sample).
    if (ImuSampleClipped(s)) {
      ++counters.imu_dropped_clipped;
      status.OnImu(s.stamp_ns, false);  // STATUS HOOK
      return;
    }
    // STATUS / DEGRADATION HOOK: the estimator clock advances; the level steps at IMU samples.
    status.SetClock(s.stamp_ns);
    status.OnImu(s.stamp_ns, true);
    degradation.Update(s.stamp_ns);
    if (last_imu_ns != kNoNode && s.stamp_ns - last_imu_ns > 5 * imu_period_ns) ++counters.imu_gaps;
    last_imu_ns = s.stamp_ns;
    if (first_imu_ns == kNoNode) first_imu_ns = s.stamp_ns;
    imu.Add(s);
    standstill.AddImu(s);

    if (!initialised) {
      if (pending_prior) {
        if (InitialiseFromPrior(*pending_prior)) pending_prior.reset();
      } else if (auto e = initializer.AddImu(s)) {
        InitialiseStatic(*e);
      } else if (InMotionEnabled()) {
        in_motion.AddImu(s);
        ProcessPending(s.stamp_ns);  // hands the beams up to this sample to the initializer
        const bool delay_over =
            s.stamp_ns - first_imu_ns >= SecondsToNs(params.init.in_motion.delay_s);
        if (new_beam_for_init && delay_over) {
          new_beam_for_init = false;
          if (auto m = in_motion.TryEstimate()) InitialiseInMotion(*m);
        }
      }
      if (!initialised) {
        imu.TrimBefore(s.stamp_ns - SecondsToNs(params.init.duration_s + 1.0));
        // Measurements before initialisation cannot be used.
        ProcessPending(s.stamp_ns);
        return;
      }
    }

    // New nodes up to this sample.
    if (params.node_policy == NodePolicy::kPerImu) {
      if (s.stamp_ns > NewestNs()) InsertNode(s.stamp_ns, true);
    } else {
      const int64_t period = SecondsToNs(params.node_period_s);
      while (next_grid_ns <= s.stamp_ns) {
        if (next_grid_ns > NewestNs()) InsertNode(next_grid_ns, true);
        next_grid_ns += period;
      }
    }
    ProcessPending(s.stamp_ns);

    bool due = params.node_policy == NodePolicy::kGrid ||
                     last_solve_ns == kNoNode ||
                     NewestNs() - last_solve_ns >= SecondsToNs(params.solve_period_s) - imu_period_ns / 2;
    // DEGRADATION HOOK: at level >= 2 a due solve waits for more nodes (counted as skipped).
    if (new_node_since_solve && due && !AllowSolve()) due = false;
    if (new_node_since_solve && due) {
      MarginaliseOld();
      Solve();
    } else {
      // IMU-rate output: one more step from the newest optimised node.
      const int64_t from = propagator.state().stamp_ns;
      if (s.stamp_ns > from) {
        imu.Segments(from, s.stamp_ns,
                     [this](const Vec3& a, const Vec3& g, double dt) { propagator.Integrate(a, g, dt); });
        propagator.set_stamp(s.stamp_ns);
      }
    }
    EstimatorState out = propagator.state();
    out.mode = CurrentMode();
    out.flags = Flags();
    latest_state = out;
    if (state_cb) state_cb(out);
  }
};

// ==================================================================== public API

FixedLagSmoother::FixedLagSmoother(const SmootherParams& params, const VehicleParams& vehicle)
    : impl_(std::make_unique<Impl>(params, vehicle)) {}
FixedLagSmoother::~FixedLagSmoother() = default;

void FixedLagSmoother::AddImu(const ImuSample& s) { impl_->OnImu(s); }

void FixedLagSmoother::AddLidar(const LidarOdometryMeasurement& m) {
  auto& I = *impl_;
  ++I.counters.lidar_received;
  if (!m.T_prev_curr.R.allFinite() || !m.T_prev_curr.p.allFinite() || !m.covariance.allFinite() ||
      m.stamp_ns <= m.stamp_prev_ns ||
      m.covariance.diagonal().minCoeff() <= 0.0) {
    ++I.counters.lidar_invalid;
    return;
  }
  Pending p;
  p.is_lidar = true;
  p.lidar = m;
  p.lidar.T_prev_curr.R = NormalizeRotation(m.T_prev_curr.R);
  I.pending.emplace(m.stamp_ns, std::move(p));
}

void FixedLagSmoother::AddRadar(const RadarVelocityMeasurement& m) {
  auto& I = *impl_;
  ++I.counters.radar_received;
  if (!m.valid) {
    ++I.counters.radar_not_valid;
    return;
  }
  if (!std::isfinite(m.radial_speed_mps) || !std::isfinite(m.forward_speed_mps) ||
      !std::isfinite(m.azimuth_rad) || !std::isfinite(m.elevation_rad) ||
      std::abs(m.radial_speed_mps) > I.params.radar_max_abs_speed_mps ||
      std::abs(m.forward_speed_mps) > I.params.radar_max_abs_speed_mps) {
    ++I.counters.radar_invalid;
    return;
  }
  Pending p;
  p.radar = m;
  I.pending.emplace(m.stamp_ns, std::move(p));
}

void FixedLagSmoother::SetLidarAvailable(bool available) { impl_->lidar_available = available; }

void FixedLagSmoother::SetLidarDegraded(bool degraded, int64_t stamp_ns) {
  auto& I = *impl_;
  if (degraded == I.lidar_degraded) return;
  I.lidar_degraded = degraded;
  if (degraded) {
    I.degraded_intervals.push_back({stamp_ns, std::numeric_limits<int64_t>::max()});
    // Withhold factors already in the window whose scan lies in the interval.
    for (auto& l : I.lidar) {
      if (l->m.stamp_ns >= stamp_ns && !l->withheld) {
        l->withheld = true;
        ++I.counters.lidar_withheld;
      }
    }
  } else if (!I.degraded_intervals.empty()) {
    I.degraded_intervals.back().second = stamp_ns;
  }
}

void FixedLagSmoother::SetRadarAvailable(bool available) { impl_->radar_available = available; }

bool FixedLagSmoother::InitialiseFromState(const EstimatorState& prior) {
  auto& I = *impl_;
  if (I.initialised) return false;
  if (!prior.T_world_imu.R.allFinite() || !prior.T_world_imu.p.allFinite() ||
      !prior.v_world_mps.allFinite() || !prior.accel_bias_mps2.allFinite() ||
      !prior.gyro_bias_radps.allFinite() || !prior.pose_covariance_rot_pos.allFinite() ||
      !prior.velocity_covariance_world.allFinite() || !(prior.gravity_mps2 > 5.0)) {
    return false;
  }
  EstimatorState p = prior;
  p.T_world_imu.R = NormalizeRotation(prior.T_world_imu.R);
  if (!I.InitialiseFromPrior(p)) I.pending_prior = p;
  return true;
}

bool FixedLagSmoother::initialised() const { return impl_->initialised; }

std::string FixedLagSmoother::InitialisationStatus() const {
  const auto& I = *impl_;
  if (I.initialised) return "";
  if (I.pending_prior) return "restart prior given: waiting for IMU at its stamp";
  std::string s = std::string("no prior state: waiting for a standstill (") + I.initializer.LastReason() + ")";
  if (I.InMotionEnabled())
    s += " or a radar in-motion initialisation (" +
         I.in_motion.LastReason() + ")";
  return s;
}

std::optional<EstimatorState> FixedLagSmoother::LatestState() const { return impl_->latest_state; }
std::optional<EstimatorState> FixedLagSmoother::LatestSmoothedState() const {
  return impl_->latest_smoothed;
}
void FixedLagSmoother::SetStateCallback(StateCallback cb) { impl_->state_cb = std::move(cb); }
void FixedLagSmoother::SetSmoothedCallback(SmoothedCallback cb) { impl_->smoothed_cb = std::move(cb); }
const SmootherCounters& FixedLagSmoother::counters() const { return impl_->counters; }
void FixedLagSmoother::SetLoad(uint32_t input_backlog, double behind_s) {
  impl_->degradation.SetLoad(input_backlog, behind_s);
}
SmootherStatus FixedLagSmoother::status() const {
  const auto& I = *impl_;
  SmootherStatus s;
  I.status.Fill(&s);
  s.input_backlog = I.degradation.backlog();
  s.behind_s = I.degradation.behind_s();
  s.degradation = I.degradation.level();
  s.window_nodes = static_cast<int>(I.nodes.size());
  s.pending = static_cast<uint32_t>(I.pending.size());
  s.flags = I.initialised ? I.Flags() & (kFlagRadarFused | kFlagLidarFused | kFlagBehind | kFlagEstimatorDegraded) : 0u;
  return s;
}
const SmootherParams& FixedLagSmoother::params() const { return impl_->params; }
OutputMode FixedLagSmoother::mode() const { return impl_->CurrentMode(); }
int FixedLagSmoother::window_nodes() const { return static_cast<int>(impl_->nodes.size()); }
std::vector<int64_t> FixedLagSmoother::window_stamps() const {
  std::vector<int64_t> out;
  for (const auto& [t, n] : impl_->nodes) out.push_back(t);
  return out;
}

}  // namespace roamer::estimation
