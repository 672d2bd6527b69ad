#include "roamer/eval/metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"

namespace roamer::eval {

ErrorStats ComputeStats(const std::vector<double>& e) {
  ErrorStats s;
  s.n = e.size();
  if (e.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double v : e) {
    sum += v;
    sum_sq += v * v;
  }
  const double n = static_cast<double>(e.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (double v : e) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);  // ddof = 0, as numpy.std in evo
  std::vector<double> sorted = e;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  const size_t m = sorted.size() / 2;
  s.median = sorted.size() % 2 ? sorted[m] : 0.5 * (sorted[m - 1] + sorted[m]);
  return s;
}

namespace {

template <typename T>
std::vector<T> SortedByStamp(const std::vector<T>& v) {
  std::vector<T> s = v;
  std::stable_sort(s.begin(), s.end(),
                   [](const T& a, const T& b) { return a.stamp_ns < b.stamp_ns; });
  return s;
}

// Index of the truth sample nearest to t (ties: the earlier one), or -1 if none within max_dt.
template <typename T>
long Nearest(const std::vector<T>& truth, int64_t t, int64_t max_dt_ns) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const T& a, int64_t s) { return a.stamp_ns < s; });
  long best = -1;
  int64_t best_dt = 0;
  for (auto c : {it - 1, it}) {
    if (c < truth.begin() || c >= truth.end()) continue;
    const int64_t dt = std::llabs(c->stamp_ns - t);
    if (best < 0 || dt < best_dt) {
      best = static_cast<long>(c - truth.begin());
      best_dt = dt;
    }
  }
  return (best >= 0 && best_dt <= max_dt_ns) ? best : -1;
}

// Bracketing indices (i, i+1) around t with a gap ≤ max_gap, or i == j if t hits a sample.
template <typename T>
bool Bracket(const std::vector<T>& truth, int64_t t, int64_t max_gap_ns, size_t* i, size_t* j,
             double* alpha) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const T& a, int64_t s) { return a.stamp_ns < s; });
  if (it == truth.end()) return false;
  if (it->stamp_ns == t) {
    *i = *j = static_cast<size_t>(it - truth.begin());
    *alpha = 0.0;
    return true;
  }
  if (it == truth.begin()) return false;
  const auto prev = it - 1;
  const int64_t gap = it->stamp_ns - prev->stamp_ns;
  if (gap > max_gap_ns) return false;
  *i = static_cast<size_t>(prev - truth.begin());
  *j = *i + 1;
  *alpha = static_cast<double>(t - prev->stamp_ns) / static_cast<double>(gap);
  return true;
}

}  // namespace

AssociatedPoses AssociatePoses(const std::vector<TumPose>& truth_in,
                               const std::vector<TumPose>& est_in, const AssociationParams& prm) {
  const std::vector<TumPose> truth = SortedByStamp(truth_in);
  const std::vector<TumPose> est = SortedByStamp(est_in);
  AssociatedPoses a;
  const int64_t max_dt = SecondsToNs(prm.max_dt_s);
  const int64_t max_gap = SecondsToNs(prm.max_gap_s);
  for (const TumPose& e : est) {
    if (prm.method == AssociationMethod::kNearest) {
      const long k = Nearest(truth, e.stamp_ns, max_dt);
      if (k < 0) {
        ++a.est_unmatched;
        continue;
      }
      TumPose t = truth[static_cast<size_t>(k)];
      t.stamp_ns = e.stamp_ns;
      a.truth.push_back(t);
    } else {
      size_t i, j;
      double alpha;
      if (!Bracket(truth, e.stamp_ns, max_gap, &i, &j, &alpha)) {
        ++a.est_unmatched;
        continue;
      }
      TumPose t;
      t.stamp_ns = e.stamp_ns;
      t.pose.p = (1.0 - alpha) * truth[i].pose.p + alpha * truth[j].pose.p;
      t.pose.R = truth[i].pose.q().slerp(alpha, truth[j].pose.q()).toRotationMatrix();
      a.truth.push_back(t);
    }
    a.est.push_back(e);
  }
  return a;
}

AssociatedVelocities AssociateVelocities(const std::vector<VelocitySample>& truth_in,
                                         const std::vector<VelocitySample>& est_in,
                                         const AssociationParams& prm) {
  const std::vector<VelocitySample> truth = SortedByStamp(truth_in);
  const std::vector<VelocitySample> est = SortedByStamp(est_in);
  AssociatedVelocities a;
  const int64_t max_dt = SecondsToNs(prm.max_dt_s);
  const int64_t max_gap = SecondsToNs(prm.max_gap_s);
  for (const VelocitySample& e : est) {
    VelocitySample t;
    t.stamp_ns = e.stamp_ns;
    if (prm.method == AssociationMethod::kNearest) {
      const long k = Nearest(truth, e.stamp_ns, max_dt);
      if (k < 0) {
        ++a.est_unmatched;
        continue;
      }
      t.v_body_mps = truth[static_cast<size_t>(k)].v_body_mps;
    } else {
      size_t i, j;
      double alpha;
      if (!Bracket(truth, e.stamp_ns, max_gap, &i, &j, &alpha)) {
        ++a.est_unmatched;
        continue;
      }
      t.v_body_mps = (1.0 - alpha) * truth[i].v_body_mps + alpha * truth[j].v_body_mps;
    }
    a.truth.push_back(t);
    a.est.push_back(e);
  }
  return a;
}

std::vector<std::pair<size_t, size_t>> FilterPairsByPath(const std::vector<Vec3>& positions,
                                                         double delta_m) {
  // Mirrors evo/core/filters.py filter_pairs_by_path(..., all_pairs=False) line by line.
  std::vector<size_t> ids;
  if (positions.empty()) return {};
  Vec3 previous = positions[0];
  double current_path = 0.0;
  for (size_t i = 0; i < positions.size(); ++i) {
    current_path += (positions[i] - previous).norm();
    previous = positions[i];
    if (current_path >= delta_m) {
      ids.push_back(i);
      current_path = 0.0;
    }
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  return pairs;
}

namespace {
Eigen::Matrix4d Homogeneous(const Pose3& T) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.block<3, 3>(0, 0) = T.R;
  M.block<3, 1>(0, 3) = T.p;
  return M;
}
}  // namespace

RpeResult ComputeRpe(const AssociatedPoses& a, double delta_m, PairsFrom pairs_from) {
  RpeResult r;
  const std::vector<TumPose>& path = pairs_from == PairsFrom::kEstimate ? a.est : a.truth;
  std::vector<Vec3> positions;
  positions.reserve(path.size());
  for (const auto& p : path) positions.push_back(p.pose.p);
  r.pairs = FilterPairsByPath(positions, delta_m);
  for (const auto& [i, j] : r.pairs) {
    const Pose3 Q_rel = a.truth[i].pose.Inverse() * a.truth[j].pose;
    const Pose3 P_rel = a.est[i].pose.Inverse() * a.est[j].pose;
    const Pose3 E = Q_rel.Inverse() * P_rel;
    r.full.push_back((Homogeneous(E) - Eigen::Matrix4d::Identity()).norm());
    r.trans_m.push_back(E.p.norm());
    r.rot_deg.push_back(LogSO3(E.R).norm() * 180.0 / M_PI);
  }
  r.full_stats = ComputeStats(r.full);
  r.trans_stats = ComputeStats(r.trans_m);
  r.rot_stats = ComputeStats(r.rot_deg);
  return r;
}

Pose3 ComputeAlignment(const AssociatedPoses& a, Alignment alignment) {
  const size_t n = a.est.size();
  if (alignment == Alignment::kNone || n < 3) return Pose3::Identity();
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (size_t k = 0; k < n; ++k) {
    src.col(static_cast<long>(k)) = a.est[k].pose.p;
    dst.col(static_cast<long>(k)) = a.truth[k].pose.p;
  }
  Pose3 T;
  if (alignment == Alignment::kSe3) {
    const Eigen::Matrix4d M = Eigen::umeyama(src, dst, false);
    T.R = M.block<3, 3>(0, 0);
    T.p = M.block<3, 1>(0, 3);
    return T;
  }
  // Yaw only: the angle maximising Σ (R_z(ψ) e_k)·t_k over centred points has the closed form
  // ψ = atan2(Σ e_x t_y − e_y t_x, Σ e_x t_x + e_y t_y); the translation follows from centroids.
  const Vec3 ms = src.rowwise().mean();
  const Vec3 md = dst.rowwise().mean();
  double s_sin = 0.0, s_cos = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const Vec3 e = src.col(static_cast<long>(k)) - ms;
    const Vec3 t = dst.col(static_cast<long>(k)) - md;
    s_sin += e.x() * t.y() - e.y() * t.x();
    s_cos += e.x() * t.x() + e.y() * t.y();
  }
  T.R = Eigen::AngleAxisd(std::atan2(s_sin, s_cos), Vec3::UnitZ()).toRotationMatrix();
  T.p = md - T.R * ms;
  return T;
}

ApeResult ComputeApe(const AssociatedPoses& a, Alignment alignment) {
  ApeResult r;
  r.T_truth_est = ComputeAlignment(a, alignment);
  for (size_t k = 0; k < a.est.size(); ++k)
    r.trans_m.push_back((r.T_truth_est * a.est[k].pose.p - a.truth[k].pose.p).norm());
  r.trans_stats = ComputeStats(r.trans_m);
  return r;
}

VelocityErrors ComputeVelocityErrors(const AssociatedVelocities& a) {
  VelocityErrors v;
  for (size_t k = 0; k < a.est.size(); ++k) {
    const Vec3 e = a.est[k].v_body_mps - a.truth[k].v_body_mps;
    v.fwd_mps.push_back(e.x());
    v.lat_mps.push_back(e.y());
    v.vert_mps.push_back(e.z());
  }
  v.fwd = ComputeStats(v.fwd_mps);
  v.lat = ComputeStats(v.lat_mps);
  v.vert = ComputeStats(v.vert_mps);
  return v;
}

}  // namespace roamer::eval
