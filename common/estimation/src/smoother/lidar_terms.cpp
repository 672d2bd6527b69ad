// LiDAR relative pose factors (lidar_relative_pose_factor.h) between the nodes at the two scan
// times, Huber-robustified. A scan is fused when it lies inside the window after initialisation,
// outside any degraded interval, and overlaps no LiDAR factor already fused. With the LiDAR time
// offset (smoother.calibration.lidar_time_offset) the factor is lidar_time_offset_factor.h: each
// end carried back over [t_k − δt̂, t_k] by the IMU (Refresh), rebuilt when δt̂ moves by more than
// kCarryRebuildS or an end node's bias moves past the re-propagation thresholds.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "roamer/estimation/smoother_factor_glue.h"
#include "roamer/core/time.h"
#include "roamer/estimation/lidar_time_offset_factor.h"
#include "terms.h"

namespace roamer::estimation {

namespace {
// The carry is linear in ε = δt − δt̂ (lidar_time_offset_factor.h): its error is ½ ε² of the
// angular and linear acceleration, at 1 ms and 20 m/s² of bumps 1e-5 m, far below the odometry's
// noise, and the rebuilds move the linearisation with the estimate.
constexpr double kCarryRebuildS = 0.001;

// The IMU's motion of the node at t back to t − s, integrated at the node's bias (Forster's
// preintegration over the short interval), and the bias-corrected gyro at t − s. Nothing if the
// buffer does not cover the interval (a node at the window's old end after the buffer was trimmed,
// or a negative offset at the newest IMU sample).
std::optional<LidarEndCarry> CarryFromImu(const SmootherImuBuffer& imu, const ImuNoiseParams& noise, const Node& n,
                                          double td_s, double gravity_mps2) {
  const int64_t taken_ns = n.t_ns - SecondsToNs(td_s);
  const int64_t lo_ns = std::min(taken_ns, n.t_ns), hi_ns = std::max(taken_ns, n.t_ns);
  if (imu.empty() || !imu.Covers(lo_ns, hi_ns)) return std::nullopt;
  ImuPreintegration pre(n.ba(), n.bg(), noise, ImuPreintegration::Keep::kDeltasOnly);
  imu.Segments(lo_ns, hi_ns, [&pre](const Vec3& a, const Vec3& w, double dt) { pre.Integrate(a, w, dt); });
  Vec3 accel_taken = Vec3::Zero(), gyro_taken = Vec3::Zero();
  imu.Interpolate(taken_ns, &accel_taken, &gyro_taken);
  return LidarEndCarry::FromImu(NsToSeconds(n.t_ns - taken_ns), pre.dR(), pre.dv(), pre.dp(), gyro_taken - n.bg(),
                                gravity_mps2);
}
}  // namespace

LidarTerms::LidarTerms(const SmootherParams& params)
    : params_(params), huber_(std::make_unique<ceres::HuberLoss>(params.lidar_huber_scale)) {}

bool LidarTerms::InDegradedInterval(int64_t t_ns) const {
  for (const auto& [a, b] : degraded_intervals_) {
    if (t_ns >= a && t_ns <= b) return true;
  }
  return false;
}

int64_t LidarTerms::DegradedSince() const {
  return degraded_intervals_.empty() ? kNoNode : degraded_intervals_.back().first;
}

void LidarTerms::Evaluate(const Window& w, SmootherStatusTracker* status) {
  for (auto& l : entries_) {
    if (l->status_evaluated || l->withheld || !l->factor) continue;
    Node* a = w.Find(l->t0_ns);
    Node* b = w.Find(l->t1_ns);
    if (a == nullptr || b == nullptr) continue;
    l->status_evaluated = true;
    status->OnEvaluated(SmootherStatusTracker::kLidar, l->m.stamp_ns,
                        WhitenedResidualNorm(*l->factor, Blocks(w, *a, *b)));
  }
}

void LidarTerms::Process(const LidarOdometryMeasurement& m, const Window& w, int64_t init_stamp_ns,
                         const NodeAt& node_at, SmootherCounters* counters, SmootherStatusTracker* status) {
  if (!params_.UsesLidar()) {
    ++counters->lidar_withheld;
    return;
  }
  if (m.stamp_prev_ns < init_stamp_ns) {
    ++counters->before_init_dropped;
    return;
  }
  if (m.stamp_prev_ns < w.OldestNs()) {
    ++counters->lidar_too_old_dropped;
    status->On(SmootherStatusTracker::kLidar, SmootherStatusTracker::kTooLate);
    return;
  }
  if (InDegradedInterval(m.stamp_ns) || (degraded_ && m.stamp_ns >= DegradedSince())) {
    ++counters->lidar_withheld;
    return;
  }
  // One odometry source relates each interval once: a factor overlapping one already in the
  // window (a second LiDAR bridge, or a replayed duplicate) would count the same motion twice
  // or contradict it. The first one fused is kept; consecutive scans only share an end point.
  for (const auto& l : entries_) {
    if (m.stamp_prev_ns < l->m.stamp_ns && l->m.stamp_prev_ns < m.stamp_ns) {
      ++counters->lidar_dropped_overlap;
      return;
    }
  }
  if (m.stamp_ns < w.NewestNs()) ++counters->lidar_late_inserted;
  Node* n0 = node_at(m.stamp_prev_ns);
  Node* n1 = node_at(m.stamp_ns);
  if (n0 == n1) {  // kPerImu snapping both ends to one node: nothing to relate
    ++counters->lidar_invalid;
    return;
  }
  auto e = std::make_unique<Entry>();
  e->m = m;
  e->t0_ns = n0->t_ns;
  e->t1_ns = n1->t_ns;
  if (params_.calibration.lidar_time_offset) {
    // The first-order carry with the increment's mean rate until Refresh has the IMU's carries
    // (and kept if the IMU never covers an end).
    auto f = LidarTimeOffsetFactor::CreateFirstOrder(m.T_prev_curr, m.covariance * params_.lidar_cov_scale,
                                                     NsToSeconds(n1->t_ns - n0->t_ns));
    if (f) e->factor = std::move(*f);
  } else {
    e->factor = MakeLidarFactor(m.T_prev_curr, m.covariance * params_.lidar_cov_scale);
  }
  if (!e->factor) {  // covariance not SPD
    ++counters->lidar_invalid;
    return;
  }
  ++n0->lidar_refs;
  ++n1->lidar_refs;
  entries_.push_back(std::move(e));
  ++counters->lidar_used;
}

void LidarTerms::Refresh(const Window& w, const SmootherImuBuffer& imu, const ImuNoiseParams& noise,
                         double gravity_mps2) {
  if (!params_.calibration.lidar_time_offset) return;
  const double td_s = w.calib.lidar_td[0];
  for (auto& l : entries_) {
    if (l->withheld || !l->factor) continue;
    const Node* ends[2] = {w.Find(l->t0_ns), w.Find(l->t1_ns)};
    if (ends[0] == nullptr || ends[1] == nullptr) continue;
    bool stale = !l->carried || std::abs(td_s - l->td_lin_s) > kCarryRebuildS;
    for (int k = 0; k < 2 && !stale; ++k) stale = BiasMovedSince(*ends[k], l->bias_lin_a[k], l->bias_lin_g[k], params_);
    if (!stale) continue;
    const std::optional<LidarEndCarry> ca = CarryFromImu(imu, noise, *ends[0], td_s, gravity_mps2);
    const std::optional<LidarEndCarry> cb = CarryFromImu(imu, noise, *ends[1], td_s, gravity_mps2);
    if (!ca || !cb) continue;  // keeps the factor it has
    auto f = LidarTimeOffsetFactor::Create(l->m.T_prev_curr, l->m.covariance * params_.lidar_cov_scale, *ca, *cb);
    if (!f) continue;
    l->factor = std::move(*f);
    l->carried = true;
    l->td_lin_s = td_s;
    for (int k = 0; k < 2; ++k) {
      l->bias_lin_a[k] = ends[k]->ba();
      l->bias_lin_g[k] = ends[k]->bg();
    }
  }
}

void LidarTerms::SetDegraded(bool degraded, int64_t stamp_ns, SmootherCounters* counters) {
  if (degraded == degraded_) return;
  degraded_ = degraded;
  if (degraded) {
    degraded_intervals_.push_back({stamp_ns, std::numeric_limits<int64_t>::max()});
    for (auto& l : entries_) {
      if (l->m.stamp_ns >= stamp_ns && !l->withheld) {
        l->withheld = true;
        ++counters->lidar_withheld;
      }
    }
  } else if (!degraded_intervals_.empty()) {
    degraded_intervals_.back().second = stamp_ns;
  }
}

void LidarTerms::Collect(const Window& w, std::vector<Term>* out) const {
  for (const auto& l : entries_) {
    if (l->withheld) continue;
    Node& a = w.At(l->t0_ns);
    Node& b = w.At(l->t1_ns);
    out->push_back({l->factor.get(), huber_.get(), params_.lidar_huber_scale, Blocks(w, a, b), l->t0_ns,
                    l->factor.serial()});
  }
}

std::vector<double*> LidarTerms::Blocks(const Window& w, const Node& a, const Node& b) const {
  // Nodes and the calibration block belong to the window; the factors only read them.
  Node& na = const_cast<Node&>(a);
  Node& nb = const_cast<Node&>(b);
  if (!params_.calibration.lidar_time_offset) return {na.pose, nb.pose};
  return {na.pose, na.vel, nb.pose, nb.vel, const_cast<Window&>(w).calib.lidar_td};
}

void LidarTerms::OnNodeMarginalised(int64_t t_ns, const Window& w) {
  for (auto& l : entries_) {
    if (l->t0_ns == t_ns || l->t1_ns == t_ns) {
      if (Node* n = w.Find(l->t0_ns)) --n->lidar_refs;
      if (Node* n = w.Find(l->t1_ns)) --n->lidar_refs;
    }
  }
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [t_ns](const std::unique_ptr<Entry>& l) {
                                  return l->t0_ns == t_ns || l->t1_ns == t_ns;
                                }),
                 entries_.end());
}

}  // namespace roamer::estimation
