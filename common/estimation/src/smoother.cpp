// The façade and the smoother's bookkeeping: when nodes come and go, the solve, the marginalisation
// and the IMU-rate output. What each measurement kind contributes lives in smoother/*_terms.cpp,
// the nodes in smoother/window.h, the start in smoother/initial_state.h, the input checks in
// smoother/input_checks.h, the covariance in smoother/covariance.cpp.
#include "roamer/estimation/smoother.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <map>
#include <set>
#include <variant>

#include "roamer/core/time.h"
#include "roamer/estimation/initializer.h"
#include "roamer/estimation/marginalization.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/prior_event.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/estimation/smoother_status.h"
#include "roamer/estimation/standstill_detector.h"
#include "roamer/estimation/state_propagator.h"
#include "smoother/block_solver.h"
#include "smoother/covariance.h"
#include "smoother/initial_state.h"
#include "smoother/input_checks.h"
#include "smoother/terms.h"
#include "smoother/window.h"

namespace roamer::estimation {

namespace {

/// The vehicle's IMU spec with the smoother's noise scales applied (what the estimator assumes).
ImuNoiseSpec ScaledImu(ImuNoiseSpec imu, const SmootherParams& p) {
  imu.gyro_noise_density *= p.gyro_noise_scale;
  imu.accel_noise_density *= p.accel_noise_scale;
  imu.gyro_random_walk *= p.imu_bias_walk_scale;
  imu.accel_random_walk *= p.imu_bias_walk_scale;
  return imu;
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
        degradation(p.degradation),
        lidar_terms(params),
        radar_terms(params),
        calibration_terms(params) {
    vehicle.imu = ScaledImu(v.imu, p);
    noise.gyro_noise_density = vehicle.imu.gyro_noise_density;
    noise.accel_noise_density = vehicle.imu.accel_noise_density;
    noise.gyro_random_walk = vehicle.imu.gyro_random_walk;
    noise.accel_random_walk = vehicle.imu.accel_random_walk;
    imu_period_ns = SecondsToNs(1.0 / v.imu.rate_hz);
  }

  // ---- configuration
  SmootherParams params;
  VehicleParams vehicle;
  ImuNoiseParams noise;
  int64_t imu_period_ns = 2'500'000;
  PoseManifold pose_manifold;

  // ---- status
  bool initialised = false;
  std::optional<EstimatorState> pending_prior;
  double gravity = 9.80665;
  bool lidar_available = true;
  bool radar_available = true;
  bool restarted = false;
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

  // ---- window and terms
  SmootherImuBuffer imu;
  Window window;
  ImuTerms imu_terms;
  LidarTerms lidar_terms;
  RadarTerms radar_terms;
  CalibrationTerms calibration_terms;
  StandstillTerms standstill_terms;
  PriorTerms prior_terms;
  std::unique_ptr<MarginalizationPrior> marg;
  uint64_t marg_serial = 0;  ///< marg's version for the block solver's cache (window.h OwnedCost)
  /// The marginalisation prior as a window term (marg must be set).
  Term MargTerm() const { return {marg->factor(), nullptr, 0.0, marg->blocks(), kNoNode, marg_serial}; }
  std::vector<int64_t> leaving;  ///< MarginaliseOld's scratch: the nodes leaving the lag
  std::set<const double*> drop;  ///< and their blocks
  BlockSolver block_solver;  ///< linear_solver: block_elimination (keeps its buffers across solves)
  /// Measurements waiting for the IMU to pass their stamp (LiDAR keyed by its scan end).
  std::multimap<int64_t, formats::InputEvent> pending;
  int64_t next_grid_ns = kNoNode;
  int64_t init_stamp_ns = kNoNode;  ///< first node's time (measurements before it: no state)
  int64_t last_solve_ns = kNoNode;
  bool new_node_since_solve = false;
  // Covariance of the newest node after the last solve (the output's [δθ; δp] order).
  Mat6 newest_pose_cov = Mat6::Identity() * 1e-2;
  Mat3 newest_vel_cov = Mat3::Identity() * 1e-2;

  // ------------------------------------------------------------------ status
  OutputMode CurrentMode() const {
    if (!initialised) return OutputMode::kInitialising;
    const bool l = params.UsesLidar() && lidar_available && !lidar_terms.degraded();
    const bool r = params.UsesRadar() && radar_available;
    if (l && r) return OutputMode::kLRI;
    if (l) return OutputMode::kLI;
    if (r) return OutputMode::kRI;
    return OutputMode::kImuOnly;
  }

  uint32_t Flags() const {
    uint32_t f = 0;
    if (!window.empty() && window.Newest().standstill) f |= kFlagStandstill;
    if (params.UsesLidar() && !lidar_available) f |= kFlagLidarDropout;
    if (params.UsesLidar() && lidar_terms.degraded()) f |= kFlagLidarDegraded;
    if (params.UsesRadar() && !radar_available) f |= kFlagRadarDropout;
    if (restarted) f |= kFlagRestartedFromPrior;
    if (in_motion_init) f |= kFlagInMotionInit;
    // What was fused in the last 0.5 s, behind, degraded (smoother_status.h, degradation.h).
    f |= status.FusedFlags(params.UsesLidar(), params.UsesRadar());
    if (degradation.behind()) f |= kFlagBehind;
    if (degradation.level() != DegradationLevel::kNominal) f |= kFlagEstimatorDegraded;
    return f;
  }

  bool InMotionEnabled() const { return params.UsesRadar() && params.init.in_motion.enabled; }

  // ------------------------------------------------------------------ nodes
  Node* InsertNode(int64_t t, bool grid) {
    Node* n = window.Insert(t, grid, imu, vehicle.imu, gravity);
    n->standstill = standstill.IsStill(t);
    if (n->standstill) ++counters.standstill_nodes;
    ++counters.nodes_created;
    degradation.OnNode();  // counts towards the next solve (degradation)
    new_node_since_solve = true;
    return n;
  }

  /// Removes node t and the terms keyed by it; terms ending at t are rebuilt by RefreshTerms.
  void RemoveNode(int64_t t) {
    imu_terms.OnNodeRemoved(t);
    standstill_terms.OnNodeRemoved(t);
    window.Erase(t);
  }

  /// The node a LiDAR scan time is tied to: an existing node at t, a new node at t (replacing a
  /// free grid node closer than min_node_gap_s), or for kPerImu the nearest node.
  Node* EnsureNodeAt(int64_t t) {
    if (Node* n = window.Find(t)) return n;
    const auto& nodes = window.nodes();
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
          n->t_ns != window.OldestNs() && !(marg && marg->Involves(n->pose))) {
        RemoveNode(n->t_ns);
        break;
      }
    }
    return InsertNode(t, /*grid=*/false);
  }

  // ------------------------------------------------------------------ measurements
  void ProcessPending(int64_t up_to_ns) {
    while (!pending.empty() && pending.begin()->first <= up_to_ns) {
      const formats::InputEvent e = std::move(pending.begin()->second);
      pending.erase(pending.begin());
      const auto* radar = std::get_if<RadarVelocityMeasurement>(&e);
      if (!initialised) {
        if (radar && radar->valid && InMotionEnabled()) {
          in_motion.AddRadar(*radar);
          new_beam_for_init = true;
        }
        ++counters.before_init_dropped;
        continue;
      }
      if (const auto* lidar = std::get_if<LidarOdometryMeasurement>(&e)) {
        lidar_terms.Process(*lidar, window, init_stamp_ns, [this](int64_t t) { return EnsureNodeAt(t); },
                            &counters, &status);
      } else if (radar) {
        standstill.AddRadar(*radar);
        radar_terms.Process(*radar, window, init_stamp_ns, &counters, &status, &degradation);
      }
    }
  }

  // ------------------------------------------------------------------ terms
  /// Brings every derived factor up to date with the current node set and bias estimates.
  void RefreshTerms() {
    imu_terms.Refresh(window, imu, noise, params, gravity, &counters);
    standstill_terms.Refresh(window, params.standstill);
    radar_terms.Refresh(window, imu, noise, vehicle.T_imu_radar, gravity);
    lidar_terms.Refresh(window, imu, noise, gravity);
  }

  /// Test ratio of each radar beam and LiDAR scan entering its first solve, at the nodes' values
  /// before that solve (smoother_status.h).
  void EvaluateNewMeasurements() {
    radar_terms.Evaluate(window, &status);
    lidar_terms.Evaluate(window, &status);
  }

  /// Every measurement term of the current window (not the anchor, not the prior), in a fixed
  /// order: the solve, the marginalisation and the covariance see the same list.
  std::vector<Term> CollectTerms() const {
    std::vector<Term> terms;
    imu_terms.Collect(window, &terms);
    lidar_terms.Collect(window, &terms);
    radar_terms.Collect(window, &terms);
    standstill_terms.Collect(window, &terms);
    prior_terms.Collect(window, &terms);
    calibration_terms.Collect(window, &terms);
    return terms;
  }

  // ------------------------------------------------------------------ marginalisation
  /// Marginalises the nodes that left the lag, up to kMaxNodesPerElimination in one elimination:
  /// the leaving nodes' blocks are dropped together, so the terms are refreshed and collected once
  /// per window move, and the previous prior's rows pass through one QR instead of one per node.
  /// (The Schur complement of several blocks equals that of one after another at the same
  /// linearisation point, and no solve runs between them.) The bound: the elimination is a dense
  /// QR whose cost grows with the cube of the columns dropped, so a smoother seconds behind (a
  /// node per IMU sample under overload: hundreds of nodes leave at once) marginalises them in
  /// chunks, at a cost linear in their number, instead of one QR of thousands of columns.
  static constexpr size_t kMaxNodesPerElimination = 8;
  void MarginaliseOld() {
    while (MarginaliseOldest(kMaxNodesPerElimination)) {
    }
    imu.TrimBefore(window.OldestNs());
  }
  /// The oldest nodes beyond the lag, at most max_nodes of them; false: none left the lag.
  bool MarginaliseOldest(size_t max_nodes) {
    const int64_t lag_ns = SecondsToNs(params.lag_s);
    leaving.clear();
    const auto& nodes = window.nodes();
    for (auto it = nodes.begin(); it != nodes.end() && leaving.size() < max_nodes; ++it) {
      if (window.size() - leaving.size() <= 2 || window.NewestNs() - it->first <= lag_ns) break;
      leaving.push_back(it->first);
    }
    if (leaving.empty()) return false;
    RefreshTerms();
    drop.clear();
    for (int64_t t : leaving) {
      const Node& n = window.At(t);
      drop.insert(n.pose);
      drop.insert(n.vel);
      drop.insert(n.bias);
    }
    auto info = std::make_unique<MarginalizationPrior>();
    if (marg) info->AddPrevious(*marg, drop);
    for (const Term& term : CollectTerms()) {
      bool touches = false;
      for (double* b : term.blocks) touches |= drop.count(b) > 0;
      if (touches) info->AddTerm(term.cost, term.huber_scale, term.blocks, drop);
    }
    // The calibration priors join the marginalisation prior, so that their information also
    // takes part in the random walk of the calibration blocks over the window's step: from the
    // first leaving node to the first node that stays.
    for (const Term& term : calibration_terms.PendingPriors(window)) {
      info->AddTerm(term.cost, term.huber_scale, term.blocks, drop);
    }
    const auto first_kept = std::next(nodes.begin(), static_cast<std::ptrdiff_t>(leaving.size()));
    calibration_terms.AddRandomWalks(window, NsToSeconds(first_kept->first - leaving.front()), info.get());
    if (info->Marginalise()) {
      marg = std::move(info);
      marg_serial = NextCostSerial();
      calibration_terms.SetPriorsInMarginal(true);
    } else {
      // The factor library refused (e.g. non-finite terms). The previous prior refers to the
      // old nodes' blocks, which are freed below, so it cannot be kept: the window goes on
      // without a prior (its information is lost; the anchor still holds the gauge); counted.
      marg.reset();
      calibration_terms.SetPriorsInMarginal(false);
      ++counters.marginalisation_failures;
    }
    for (int64_t t : leaving) {
      radar_terms.OnNodeMarginalised(t);
      lidar_terms.OnNodeMarginalised(t, window);
      prior_terms.OnNodeMarginalised(t);
      RemoveNode(t);
      ++counters.nodes_marginalised;
    }
    return true;
  }

  // ------------------------------------------------------------------ solve
  /// What AfterSolve needs of a solve, from Ceres or the block solver.
  struct SolveOutcome {
    bool usable = false;
    bool converged = false;
    int iterations = 0;
    double initial_cost = 0.0, final_cost = 0.0;
    /// The block solver's covariance of the newest node (it falls out of its elimination);
    /// nullopt: AfterSolve computes it from the terms (Ceres path), or it could not be formed.
    bool covariance_done = false;
    std::optional<std::pair<Mat6, Mat3>> covariance;
    double covariance_time_s = 0.0;
    SolveWork work;
  };

  void Solve() {
    const auto t_start = std::chrono::steady_clock::now();
    RefreshTerms();
    if (params.linear_solver == LinearSolver::kBlockElimination && SolveByBlocks(t_start)) return;
    SolveWithCeres(t_start);
  }

  /// The window's own solve (smoother/block_solver.h); false when a term is on a block that is no
  /// node's (then Ceres solves), with nothing changed.
  bool SolveByBlocks(std::chrono::steady_clock::time_point t_start) {
    prior_terms.UpdateAnchor(window);
    const Term anchor = prior_terms.AnchorTerm(window);
    std::vector<Term> terms = CollectTerms();
    if (marg) terms.push_back(MargTerm());
    terms.push_back(anchor);
    if (!block_solver.Handles(window, terms)) return false;
    EvaluateNewMeasurements();  // test ratios before the measurements are fused
    BlockSolveOptions o;
    o.max_iterations = degradation.Iterations(params.max_iterations);
    o.initial_trust_region_radius = params.initial_trust_region_radius;
    o.compute_covariance = params.compute_covariance;
    o.relinearize_threshold = params.relinearize_threshold;
    const BlockSolveSummary bs = block_solver.Solve(terms, o);
    SolveOutcome out;
    out.usable = bs.usable;
    out.converged = bs.converged;
    out.iterations = bs.iterations;
    out.initial_cost = bs.initial_cost;
    out.final_cost = bs.final_cost;
    out.covariance_done = true;
    out.covariance_time_s = bs.covariance_time_s;
    if (bs.has_covariance) out.covariance = std::make_pair(bs.pose_cov_tangent, bs.vel_cov);
    out.work = bs.work;
    AfterSolve(out, &terms, anchor, static_cast<int>(terms.size()), t_start);
    return true;
  }

  void SolveWithCeres(std::chrono::steady_clock::time_point t_start) {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (auto& [t, n] : window.nodes()) {
      problem.AddParameterBlock(n->pose, 7, &pose_manifold);
      problem.AddParameterBlock(n->vel, 3);
      problem.AddParameterBlock(n->bias, 6);
    }
    calibration_terms.AddToProblem(&problem, window);
    prior_terms.UpdateAnchor(window);
    const Term anchor = prior_terms.AnchorTerm(window);
    problem.AddResidualBlock(anchor.cost, nullptr, anchor.blocks);
    int blocks = 1;
    EvaluateNewMeasurements();  // test ratios before the measurements are fused
    std::vector<Term> terms = CollectTerms();  // the solve's, reused by the covariance
    for (const Term& term : terms) {
      problem.AddResidualBlock(term.cost, term.loss, term.blocks);
      ++blocks;
    }
    if (marg) {
      problem.AddResidualBlock(marg->factor(), nullptr, marg->blocks());
      ++blocks;
    }
    ceres::Solver::Options so;
    so.max_num_iterations = degradation.Iterations(params.max_iterations);
    so.num_threads = 1;
    so.minimizer_progress_to_stdout = false;
    so.logging_type = ceres::SILENT;
    switch (params.linear_solver) {
      case LinearSolver::kDenseSchur: so.linear_solver_type = ceres::DENSE_SCHUR; break;
      case LinearSolver::kSparseNormalCholesky:
        so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
        break;
      case LinearSolver::kDenseQr: so.linear_solver_type = ceres::DENSE_QR; break;
      case LinearSolver::kBlockElimination: so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY; break;
    }
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.initial_trust_region_radius = params.initial_trust_region_radius;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    SolveOutcome out;
    out.usable = summary.IsSolutionUsable();
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    out.iterations = static_cast<int>(summary.iterations.size());
    out.initial_cost = summary.initial_cost;
    out.final_cost = summary.final_cost;
    AfterSolve(out, &terms, anchor, blocks, t_start);
  }

  /// The one place after a solve: counters, the newest node's covariance, the smoothed output and
  /// the re-based IMU-rate output. `terms` are the solve's measurement terms (the prior and the
  /// anchor are appended here for the covariance).
  void AfterSolve(const SolveOutcome& summary, std::vector<Term>* terms_in, const Term& anchor,
                  int blocks, std::chrono::steady_clock::time_point t_start) {
    std::vector<Term>& terms = *terms_in;
    ++counters.solves;
    if (!summary.usable) ++counters.solve_failures;

    Node& newest = window.Newest();
    const auto t_cov = std::chrono::steady_clock::now();
    if (params.compute_covariance && summary.covariance_done) {
      if (summary.covariance) SetNewestCovariance(&newest, summary.covariance->first, summary.covariance->second);
    } else if (params.compute_covariance) {
      if (marg) terms.push_back(MargTerm());
      terms.push_back(anchor);
      UpdateNewestCovariance(&newest, terms);
    }
    const auto t_end = std::chrono::steady_clock::now();
    const double solve_s = std::chrono::duration<double>(t_end - t_start).count();
    counters.last_covariance_time_s = summary.covariance_done ? summary.covariance_time_s
                                                              : std::chrono::duration<double>(t_end - t_cov).count();
    counters.last_solve_time_s = solve_s;
    counters.max_solve_time_s = std::max(counters.max_solve_time_s, solve_s);
    counters.total_solve_time_s += solve_s;
    // The solve's time and iterations, for the status and the degradation controller.
    status.OnSolve(solve_s, summary.iterations);
    degradation.OnSolveTime(solve_s);
    degradation.OnSolve();
    last_solve_ns = newest.t_ns;
    new_node_since_solve = false;

    EstimatorState s = NodeState(newest, gravity);
    s.pose_covariance_rot_pos = newest_pose_cov;
    s.velocity_covariance_world = newest_vel_cov;
    Vec3 acc = Vec3::Zero(), w = Vec3::Zero();
    imu.Interpolate(newest.t_ns, &acc, &w);
    s.omega_imu_radps = w - s.gyro_bias_radps;
    s.mode = CurrentMode();
    s.flags = Flags() | kFlagSmoothed;
    latest_smoothed = s;
    if (smoothed_cb) {
      SmoothedOutput out;
      out.state = s;
      out.solve_time_s = solve_s;
      out.iterations = summary.iterations;
      out.converged = summary.converged;
      out.initial_cost = summary.initial_cost;
      out.final_cost = summary.final_cost;
      out.nodes = static_cast<int>(window.size());
      out.residual_blocks = blocks;
      out.work = summary.work;
      smoothed_cb(out);
    }
    // Re-base the IMU-rate output on the newest node and catch up to the newest sample.
    s.flags &= ~kFlagSmoothed;
    propagator.Reset(s);
    imu.Segments(newest.t_ns, imu.back_ns(),
                 [this](const Vec3& a, const Vec3& g, double dt) { propagator.Integrate(a, g, dt); });
    propagator.set_stamp(imu.back_ns());
  }

  /// The newest node's covariance after a solve (kept as is when it cannot be formed), with the
  /// anchor's position and yaw uncertainty added back; the node keeps it for when it is the anchor.
  void UpdateNewestCovariance(Node* n, const std::vector<Term>& terms) {
    Mat6 rot_pos;
    Mat3 vel_cov;
    // Without calibration blocks every term is on node blocks: the block solver's elimination
    // (buffers kept across solves) gives the same marginal as covariance.h's general pass.
    if (calibration_terms.Blocks(window).empty() && block_solver.Handles(window, terms)) {
      if (block_solver.NewestCovariance(terms, &rot_pos, &vel_cov))
        SetNewestCovariance(n, rot_pos, vel_cov);
      return;
    }
    Eigen::MatrixXd calib_cov;
    if (!NewestNodeCovariance(window, terms, &rot_pos, &vel_cov, calibration_terms.Blocks(window), &calib_cov))
      return;
    if (calib_cov.rows() >= 4) calibration_terms.SetCovariance(calib_cov);
    SetNewestCovariance(n, rot_pos, vel_cov);
  }

  /// rot_pos over the pose tangent [δθ; δp], as every covariance of the window.
  void SetNewestCovariance(Node* n, Mat6 rot_pos, Mat3 vel_cov) {
    prior_terms.AddAnchorUncertainty(*n, &rot_pos, &vel_cov);
    newest_pose_cov = rot_pos;
    newest_vel_cov = vel_cov;
    n->abs_pose_cov = rot_pos;
    n->has_abs_cov = true;
  }

  // ------------------------------------------------------------------ initialisation
  void Start(const InitialState& st) {
    auto node = std::make_unique<Node>();
    node->t_ns = st.stamp_ns;
    node->grid = true;
    PoseToBlock(st.T_world_imu, node->pose);
    for (int i = 0; i < 3; ++i) {
      node->vel[i] = st.v_world_mps[i];
      node->bias[i] = st.accel_bias_mps2[i];
      node->bias[3 + i] = st.gyro_bias_radps[i];
    }
    node->standstill = st.origin == InitialState::Origin::kStandstill && standstill.IsStill(st.stamp_ns);
    gravity = st.gravity_mps2;
    restarted |= st.origin == InitialState::Origin::kPrior;
    in_motion_init |= st.origin == InitialState::Origin::kInMotion;
    prior_terms.Place(st);
    Node* first = window.Insert(std::move(node));
    ++counters.nodes_created;
    next_grid_ns = st.stamp_ns + SecondsToNs(params.node_period_s);
    init_stamp_ns = st.stamp_ns;
    initialised = true;
    // Output covariance until the first solve.
    newest_pose_cov = st.pose_cov;
    newest_vel_cov = st.vel_cov_world;
    first->abs_pose_cov = newest_pose_cov;
    first->has_abs_cov = true;
    prior_terms.ResetAnchor();
    EstimatorState s = NodeState(*first, gravity);
    s.pose_covariance_rot_pos = newest_pose_cov;
    s.velocity_covariance_world = newest_vel_cov;
    s.mode = CurrentMode();
    propagator.Reset(s);
  }

  bool StartFromPriorIfCovered(const EstimatorState& prior) {
    const std::optional<InitialState> st = StartFromPrior(prior, imu, params);
    if (!st) return false;
    Start(*st);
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
    if (!AcceptImu(s, last_imu_ns, imu_period_ns, &counters)) {
      status.OnImu(s.stamp_ns, false);
      return;
    }
    // The estimator clock advances; the degradation level steps at IMU samples.
    status.SetClock(s.stamp_ns);
    status.OnImu(s.stamp_ns, true);
    degradation.Update(s.stamp_ns);
    last_imu_ns = s.stamp_ns;
    if (first_imu_ns == kNoNode) first_imu_ns = s.stamp_ns;
    imu.Add(s);
    standstill.AddImu(s);

    if (!initialised) {
      if (pending_prior) {
        if (StartFromPriorIfCovered(*pending_prior)) pending_prior.reset();
      } else if (auto e = initializer.AddImu(s)) {
        Start(StartFromStandstill(*e, params));
      } else if (InMotionEnabled()) {
        in_motion.AddImu(s);
        ProcessPending(s.stamp_ns);  // hands the beams up to this sample to the initializer
        const bool delay_over =
            s.stamp_ns - first_imu_ns >= SecondsToNs(params.init.in_motion.delay_s);
        if (new_beam_for_init && delay_over) {
          new_beam_for_init = false;
          if (auto m = in_motion.TryEstimate()) Start(StartInMotion(*m, params));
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
      if (s.stamp_ns > window.NewestNs()) InsertNode(s.stamp_ns, true);
    } else {
      const int64_t period = SecondsToNs(params.node_period_s);
      while (next_grid_ns <= s.stamp_ns) {
        if (next_grid_ns > window.NewestNs()) InsertNode(next_grid_ns, true);
        next_grid_ns += period;
      }
    }
    ProcessPending(s.stamp_ns);

    bool due = params.node_policy == NodePolicy::kGrid ||
                     last_solve_ns == kNoNode ||
                     window.NewestNs() - last_solve_ns >= SecondsToNs(params.solve_period_s) - imu_period_ns / 2;
    // At degradation level >= 2 a due solve waits for more nodes (counted as skipped).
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
  if (!AcceptLidar(m, &I.counters)) return;
  LidarOdometryMeasurement l = m;
  l.T_prev_curr.R = NormalizeRotation(m.T_prev_curr.R);
  I.pending.emplace(m.stamp_ns, formats::InputEvent(std::move(l)));
}

void FixedLagSmoother::AddRadar(const RadarVelocityMeasurement& m) {
  auto& I = *impl_;
  ++I.counters.radar_received;
  if (!AcceptRadar(m, I.params.radar_max_abs_speed_mps, &I.counters)) return;
  I.pending.emplace(m.stamp_ns, formats::InputEvent(m));
}

void FixedLagSmoother::AddEvent(const formats::InputEvent& e) {
  if (const auto* imu = std::get_if<ImuSample>(&e)) {
    AddImu(*imu);
  } else if (const auto* l = std::get_if<LidarOdometryMeasurement>(&e)) {
    AddLidar(*l);
  } else if (const auto* r = std::get_if<RadarVelocityMeasurement>(&e)) {
    AddRadar(*r);
  } else if (const auto* a = std::get_if<formats::SensorStatusEvent>(&e)) {
    using K = formats::SensorStatusEvent::Kind;
    switch (a->kind) {
      case K::kLidarAvailable: SetLidarAvailable(a->value); break;
      case K::kLidarDegraded: SetLidarDegraded(a->value, a->stamp_ns); break;
      case K::kRadarAvailable: SetRadarAvailable(a->value); break;
    }
  } else if (const auto* p = std::get_if<formats::PriorStateEvent>(&e)) {
    InitialiseFromState(FromPriorEvent(*p));
  } else if (const auto* d = std::get_if<formats::LoadEvent>(&e)) {
    SetLoad(d->backlog, d->behind_s);  // the service's load, as it was told (degradation.h)
  }
}

void FixedLagSmoother::SetLidarAvailable(bool available) { impl_->lidar_available = available; }

void FixedLagSmoother::SetLidarDegraded(bool degraded, int64_t stamp_ns) {
  impl_->lidar_terms.SetDegraded(degraded, stamp_ns, &impl_->counters);
}

void FixedLagSmoother::SetRadarAvailable(bool available) { impl_->radar_available = available; }

bool FixedLagSmoother::InitialiseFromState(const EstimatorState& prior) {
  auto& I = *impl_;
  if (I.initialised) return false;
  if (!AcceptPrior(prior)) return false;
  EstimatorState p = prior;
  p.T_world_imu.R = NormalizeRotation(prior.T_world_imu.R);
  if (!I.StartFromPriorIfCovered(p)) I.pending_prior = p;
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
  s.window_nodes = static_cast<int>(I.window.size());
  s.pending = static_cast<uint32_t>(I.pending.size());
  s.flags = I.initialised ? I.Flags() & (kFlagRadarFused | kFlagLidarFused | kFlagBehind | kFlagEstimatorDegraded) : 0u;
  return s;
}
const SmootherParams& FixedLagSmoother::params() const { return impl_->params; }
CalibrationEstimate FixedLagSmoother::calibration() const {
  return impl_->calibration_terms.Estimate(impl_->window);
}
OutputMode FixedLagSmoother::mode() const { return impl_->CurrentMode(); }
int FixedLagSmoother::window_nodes() const { return static_cast<int>(impl_->window.size()); }
std::vector<int64_t> FixedLagSmoother::window_stamps() const { return impl_->window.Stamps(); }

}  // namespace roamer::estimation
