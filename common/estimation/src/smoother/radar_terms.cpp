// Radar velocity factors (radar_velocity_factors.h): radar beams (~63 Hz) get no node of their
// own; each is tied to its exact time through the partial preintegration from the preceding node
// (ImuPartialDelta, shared by the beams of one node interval), with ω the gyro interpolated at the
// beam time. The factor is rebuilt when the preceding node changed (a node inserted between) or
// its bias moved past the thresholds. With online calibration (smoother.calibration.*) the factor
// also takes the window's radar time offset and mounting correction blocks
// (radar_calibrated_velocity_factor.h), ω is the gyro at the instant the beam was taken (stamp −
// δt̂), and the factor is also rebuilt when δt̂ moves by more than kLeverRebuildS.
#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"
#include "roamer/estimation/imu_partial_preintegrator.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "terms.h"

namespace roamer::estimation {

RadarTerms::RadarTerms(const SmootherParams& params)
    : params_(params), huber_(std::make_unique<ceres::HuberLoss>(params.radar_huber_scale)) {}

void RadarTerms::Process(const RadarVelocityMeasurement& m, const Window& w, int64_t init_stamp_ns,
                         SmootherCounters* counters, SmootherStatusTracker* status,
                         DegradationController* degradation) {
  if (!params_.UsesRadar()) return;
  if (m.stamp_ns < init_stamp_ns) {
    ++counters->before_init_dropped;
    return;
  }
  if (m.stamp_ns < w.OldestNs()) {
    ++counters->radar_too_old_dropped;
    status->On(SmootherStatusTracker::kRadar, SmootherStatusTracker::kTooLate);
    return;
  }
  if (!degradation->KeepRadarBeam()) {  // level 3 decimates beams
    ++counters->radar_decimated;
    status->On(SmootherStatusTracker::kRadar, SmootherStatusTracker::kDecimated);
    return;
  }
  if (m.stamp_ns < w.NewestNs()) ++counters->radar_late_inserted;
  auto e = std::make_unique<Entry>();
  e->m = m;
  entries_.push_back(std::move(e));
  ++counters->radar_used;
}

void RadarTerms::Evaluate(const Window& w, SmootherStatusTracker* status) {
  for (auto& r : entries_) {
    if (r->status_evaluated || !r->factor) continue;
    Node* n = w.Find(r->node_t_ns);
    if (n == nullptr) continue;
    r->status_evaluated = true;
    status->OnEvaluated(SmootherStatusTracker::kRadar, r->m.stamp_ns, WhitenedResidualNorm(*r->factor, Blocks(w, *n)));
  }
}

namespace {
// The time-offset term needs v(t) − v(t − δt) ≈ δt·v̇, v̇_I = a + g_I − ω × v_I: the IMU's mean
// over the last kMeanImuS before the stamp, accelerometer AND gyro, not the instantaneous samples.
// Engine vibration and terrain shocks ring at 18–60 Hz with several m/s² and, through the mount,
// several 0.01 rad/s (smoother_params.h), periods comparable to δt: in an instantaneous sample they
// are noise in the regressor δt·v̇ (ω × v_I at 10 m/s turns 0.05 rad/s into 0.5 m/s²), and regressor
// noise shrinks the estimated offset towards 0 (errors in variables: the estimate is scaled by
// var(v̇)/(var(v̇) + var(noise))).
constexpr double kMeanImuS = 0.05;
// The lever arm's ω × p is the rate at the instant the beam was taken, t − δt: the gyro there, at
// the current estimate δt̂ (not ω(t): its change over δt, δt·ω̇ × p, is first order in δt like
// δt·v̇, and at turn entries and in the mount's vibration ω̇ × p is of the order of v̇). The factor
// is rebuilt when δt̂ moves by more than kLeverRebuildS; its δt Jacobian leaves this dependence
// out, so a solve sees ω fixed and the rebuilds iterate it to the consistent point.
// Measured on the miscalibrated drive (true 25 ms, LRI, seed 1), δt at the end: instantaneous
// samples everywhere 12–14 ms; mean accelerometer 14.9 ms; both means, ω(t) in the lever arm
// 32.1 ms; both means in the lever arm too 25.1 ms but −6.8 ms on the calibrated drive (the mean
// lags the beam's instant); both means and ω(t − δt̂) 23.2 ms, and 1.3 ms on the calibrated drive.
constexpr double kLeverRebuildS = 0.001;
struct MeanImu {
  Vec3 accel_mps2 = Vec3::Zero();
  Vec3 gyro_radps = Vec3::Zero();
};
MeanImu MeanImuBefore(const SmootherImuBuffer& imu, int64_t stamp_ns) {
  MeanImu sum;
  const double T = imu.Segments(stamp_ns - SecondsToNs(kMeanImuS), stamp_ns,
                                [&sum](const Vec3& a, const Vec3& w, double dt) {
                                  sum.accel_mps2 += a * dt;
                                  sum.gyro_radps += w * dt;
                                });
  if (T > 0.0) return {sum.accel_mps2 / T, sum.gyro_radps / T};
  MeanImu now;
  imu.Interpolate(stamp_ns, &now.accel_mps2, &now.gyro_radps);
  return now;
}
}  // namespace

void RadarTerms::Refresh(const Window& w, const SmootherImuBuffer& imu, const ImuNoiseParams& noise,
                         const Pose3& T_imu_radar, double gravity_mps2) {
  // The entries whose factor is out of date, by node and beam time: the beams of one node
  // interval share one walk over its samples (imu_partial_preintegrator.h).
  stale_.clear();
  for (auto& r : entries_) {
    Node* n = w.AtOrBefore(r->m.stamp_ns);
    if (n == nullptr) {
      r->factor.reset();
      continue;
    }
    const bool bias_moved = BiasMovedSince(*n, r->bias_lin_a, r->bias_lin_g, params_);
    const bool calibrating = params_.calibration.Any();
    const double td_s = calibrating ? w.calib.radar_td[0] : 0.0;
    const bool td_moved = std::abs(td_s - r->td_lin_s) > kLeverRebuildS;
    if (r->factor && r->node_t_ns == n->t_ns && !bias_moved && !td_moved) continue;
    r->node_t_ns = n->t_ns;
    r->td_lin_s = td_s;
    r->bias_lin_a = n->ba();
    r->bias_lin_g = n->bg();
    stale_.push_back(r.get());
  }
  std::stable_sort(stale_.begin(), stale_.end(), [](const Entry* a, const Entry* b) {
    return a->node_t_ns != b->node_t_ns ? a->node_t_ns < b->node_t_ns
                                        : a->m.stamp_ns < b->m.stamp_ns;
  });
  const bool calibrating = params_.calibration.Any();
  for (size_t i = 0; i < stale_.size();) {
    const int64_t node_t_ns = stale_[i]->node_t_ns;
    ImuPartialPreintegrator partials(imu, node_t_ns, stale_[i]->bias_lin_a, stale_[i]->bias_lin_g,
                                     noise);
    for (; i < stale_.size() && stale_[i]->node_t_ns == node_t_ns; ++i) {
      Entry* r = stale_[i];
      const ImuPartialDelta partial = partials.To(r->m.stamp_ns);
      // The gyro at the instant the beam was taken (td_lin_s is 0 unless calibrating).
      Vec3 acc_taken = Vec3::Zero(), gyro_taken = Vec3::Zero();
      imu.Interpolate(r->m.stamp_ns - SecondsToNs(r->td_lin_s), &acc_taken, &gyro_taken);
      if (!calibrating) {
        r->factor = MakeRadarFactor(params_.radar_factor, partial, gyro_taken, T_imu_radar, r->m,
                                    params_.radar_sigma_mps, gravity_mps2);
        continue;
      }
      const MeanImu mean = MeanImuBefore(imu, r->m.stamp_ns);
      r->factor = MakeRadarCalibratedFactor(params_.radar_factor, partial, gyro_taken, mean.accel_mps2,
                                            mean.gyro_radps, T_imu_radar, r->m, params_.radar_sigma_mps,
                                            gravity_mps2);
    }
  }
}

void RadarTerms::Collect(const Window& w, std::vector<Term>* out) const {
  for (const auto& r : entries_) {
    if (!r->factor) continue;
    Node& n = w.At(r->node_t_ns);
    out->push_back({r->factor.get(), huber_.get(), params_.radar_huber_scale, Blocks(w, n), r->node_t_ns,
                    r->factor.serial()});
  }
}

std::vector<double*> RadarTerms::Blocks(const Window& w, const Node& n) const {
  // Nodes and calibration blocks belong to the window; the factors only read them (the solver
  // writes through the same pointers).
  Node& node = const_cast<Node&>(n);
  if (!params_.calibration.Any()) return {node.pose, node.vel, node.bias};
  CalibrationBlocks& c = const_cast<Window&>(w).calib;
  return {node.pose, node.vel, node.bias, c.radar_td, c.radar_dphi};
}

void RadarTerms::OnNodeMarginalised(int64_t t_ns) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [t_ns](const std::unique_ptr<Entry>& r) {
                                  return r->node_t_ns == t_ns || r->m.stamp_ns < t_ns;
                                }),
                 entries_.end());
}

}  // namespace roamer::estimation
