#include "roamer/radar/pointcloud_ego_velocity.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

namespace roamer::radar {

namespace {
constexpr double kRad2Deg = 180.0 / M_PI;

// Least squares of b = H v over the rows in `idx`, in `dim` dimensions (2: v_z dropped).
bool Solve(const std::vector<Vec3>& h, const std::vector<double>& b, const std::vector<int>& idx, int dim, Vec3* v,
           Mat3* info) {
  Mat3 A = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  for (int i : idx) {
    A += h[i] * h[i].transpose();
    rhs += h[i] * b[i];
  }
  *info = A;
  if (dim == 2) {
    const Eigen::Matrix2d A2 = A.topLeftCorner<2, 2>();
    if (std::abs(A2.determinant()) < 1e-12) return false;
    const Eigen::Vector2d x = A2.ldlt().solve(rhs.head<2>());
    *v = Vec3(x.x(), x.y(), 0.0);
    return v->allFinite();
  }
  if (std::abs(A.determinant()) < 1e-12) return false;
  *v = A.ldlt().solve(rhs);
  return v->allFinite();
}
}  // namespace

const ParamTable<PointCloudEgoVelocityParams>& PointCloudEgoVelocityParamTable() {
  using P = PointCloudEgoVelocityParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, min_range_m, "min_range_m", "m", Range::Closed(0, 1e4), "nearer points are dropped"),
      ROAMER_PARAM(P, max_range_m, "max_range_m", "m", Range::OpenClosed(0, 1e4), "farther points are dropped (> min_range_m)"),
      ROAMER_PARAM(P, min_snr_db, "min_snr_db", "dB", Range::Closed(-1e9, 300), "weaker points are dropped (default: none)"),
      ROAMER_PARAM(P, max_abs_radial_speed_mps, "max_abs_radial_speed_mps", "m/s", Range::OpenClosed(0, 300), "implausible range rates are dropped"),
      ROAMER_PARAM(P, ransac_iterations, "ransac_iterations", "", Range::Closed(1, 100000), "minimal sets tried per scan"),
      ROAMER_PARAM(P, inlier_threshold_mps, "inlier_threshold_mps", "m/s", Range::OpenClosed(0, 10), "|residual| of an inlier"),
      ROAMER_PARAM(P, min_inliers, "min_inliers", "", Range::Closed(3, 100000), "fewer: no consensus (3: the minimal set)"),
      ROAMER_PARAM(P, min_azimuth_spread_deg, "min_azimuth_spread_deg", "deg", Range::Closed(0, 360), "inliers' azimuth range below this: degenerate"),
      ROAMER_PARAM(P, min_elevation_spread_deg, "min_elevation_spread_deg", "deg", Range::Closed(0, 180), "usable points' elevation range below this: 2-D solve"),
      ROAMER_PARAM(P, min_information_ratio, "min_information_ratio", "", Range::ClosedOpen(0, 1), "lambda_min / lambda_max of H^T H below this: degenerate"),
      ROAMER_PARAM(P, sigma_floor_mps, "sigma_floor_mps", "m/s", Range::OpenClosed(0, 10), "lower bound of the residual sigma in the covariance"),
      ROAMER_PARAM(P, max_radial_per_scan, "max_radial_per_scan", "", Range::Closed(0, 100000), "radial-speed outputs per scan (0: every inlier)"),
      ROAMER_PARAM(P, seed, "seed", "", Range::Any(), "RANSAC sampler seed"),
  };
  return t;
}

Status PointCloudEgoVelocityParams::Validate() const {
  if (Status s = CheckRanges(PointCloudEgoVelocityParamTable(), *this); !s) return s;
  if (!(max_range_m > min_range_m)) return Status::Error("max_range_m: must be > min_range_m");
  return Status::Ok();
}

const char* ToString(EgoVelocityStatus s) {
  switch (s) {
    case EgoVelocityStatus::kOk: return "ok";
    case EgoVelocityStatus::kTooFewPoints: return "too_few_points";
    case EgoVelocityStatus::kNoConsensus: return "no_consensus";
    case EgoVelocityStatus::kDegenerate: return "degenerate";
  }
  return "?";
}

EgoVelocityEstimate PointCloudEgoVelocity::Process(const RadarPointCloud& scan) const {
  EgoVelocityEstimate e;
  e.stamp_ns = scan.stamp_ns;
  e.seq = scan.seq;
  e.points = static_cast<int>(scan.points.size());
  // 1. gate
  std::vector<int> usable;
  std::vector<Vec3> h(scan.points.size(), Vec3::Zero());
  std::vector<double> b(scan.points.size(), 0.0), az(scan.points.size(), 0.0), el(scan.points.size(), 0.0);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const RadarDetection& d = scan.points[i];
    if (!d.p_radar_m.allFinite() || !std::isfinite(d.radial_speed_mps) || !std::isfinite(d.snr_db)) {
      ++e.dropped_non_finite;
      continue;
    }
    const double r = d.p_radar_m.norm();
    if (r < p_.min_range_m || r > p_.max_range_m || r <= 0 || d.snr_db < p_.min_snr_db ||
        std::abs(d.radial_speed_mps) > p_.max_abs_radial_speed_mps) {
      ++e.dropped_gate;
      continue;
    }
    const Vec3 u = d.p_radar_m / r;
    h[i] = -u;
    b[i] = d.radial_speed_mps;
    az[i] = std::atan2(u.y(), u.x());
    el[i] = std::asin(std::clamp(u.z(), -1.0, 1.0));
    usable.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(usable.size()) < p_.min_inliers) {
    e.status = EgoVelocityStatus::kTooFewPoints;
    return e;
  }
  double el_lo = 1e9, el_hi = -1e9;
  for (int i : usable) {
    el_lo = std::min(el_lo, el[i]);
    el_hi = std::max(el_hi, el[i]);
  }
  const int dim = (el_hi - el_lo) * kRad2Deg < p_.min_elevation_spread_deg ? 2 : 3;
  e.vertical_unobserved = dim == 2;

  // 2. RANSAC over minimal sets
  std::mt19937_64 gen(p_.seed * 0x9E3779B97F4A7C15ULL ^ scan.seq);
  std::uniform_int_distribution<size_t> pick(0, usable.size() - 1);
  std::vector<int> best, cur;
  double best_cost = 0.0;
  for (int it = 0; it < p_.ransac_iterations; ++it) {
    std::vector<int> set;
    for (int guard = 0; static_cast<int>(set.size()) < dim && guard < 20; ++guard) {
      const int c = usable[pick(gen)];
      if (std::find(set.begin(), set.end(), c) == set.end()) set.push_back(c);
    }
    if (static_cast<int>(set.size()) < dim) continue;
    Vec3 v;
    Mat3 info;
    Mat3 Hs = Mat3::Zero();
    for (int k = 0; k < dim; ++k) Hs.row(k) = h[set[k]].transpose();
    const double det = dim == 3 ? Hs.determinant() : Hs.topLeftCorner<2, 2>().determinant();
    if (std::abs(det) < 1e-3) continue;
    if (!Solve(h, b, set, dim, &v, &info)) continue;
    cur.clear();
    double cost = 0.0;
    for (int i : usable) {
      const double r = std::abs(b[i] - h[i].dot(v));
      if (r <= p_.inlier_threshold_mps) {
        cur.push_back(i);
        cost += r;
      }
    }
    if (cur.size() > best.size() || (cur.size() == best.size() && cost < best_cost)) {
      best = cur;
      best_cost = cost;
    }
  }
  if (static_cast<int>(best.size()) < p_.min_inliers) {
    e.status = EgoVelocityStatus::kNoConsensus;
    e.inliers = static_cast<int>(best.size());
    return e;
  }
  // 3. least squares, re-select, least squares
  Vec3 v;
  Mat3 info;
  std::vector<int> inl = best;
  for (int pass = 0; pass < 2; ++pass) {
    if (!Solve(h, b, inl, dim, &v, &info)) {
      e.status = EgoVelocityStatus::kDegenerate;
      return e;
    }
    if (pass == 1) break;
    std::vector<int> again;
    for (int i : usable)
      if (std::abs(b[i] - h[i].dot(v)) <= p_.inlier_threshold_mps) again.push_back(i);
    if (static_cast<int>(again.size()) < p_.min_inliers) break;
    inl = again;
  }
  double ss = 0.0, az_lo = 1e9, az_hi = -1e9, el_lo_in = 1e9, el_hi_in = -1e9;
  for (int i : inl) {
    const double r = b[i] - h[i].dot(v);
    ss += r * r;
    az_lo = std::min(az_lo, az[i]);
    az_hi = std::max(az_hi, az[i]);
    el_lo_in = std::min(el_lo_in, el[i]);
    el_hi_in = std::max(el_hi_in, el[i]);
  }
  const int n = static_cast<int>(inl.size());
  e.inliers = n;
  e.inlier_indices = inl;
  e.residual_rms_mps = std::sqrt(ss / n);
  e.azimuth_spread_deg = (az_hi - az_lo) * kRad2Deg;
  e.elevation_spread_deg = (el_hi_in - el_lo_in) * kRad2Deg;
  e.v_radar_mps = v;
  const double s2 = std::max(ss / std::max(1, n - dim), p_.sigma_floor_mps * p_.sigma_floor_mps);
  const Mat3 A = info;
  double lam_min = 0.0, lam_max = 0.0;
  if (dim == 3) {
    const Vec3 lam = Eigen::SelfAdjointEigenSolver<Mat3>(A).eigenvalues();  // ascending
    lam_min = lam(0);
    lam_max = lam(2);
  } else {
    const Eigen::Vector2d lam =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(Eigen::Matrix2d(A.topLeftCorner<2, 2>())).eigenvalues();
    lam_min = lam(0);
    lam_max = lam(1);
  }
  if (e.azimuth_spread_deg < p_.min_azimuth_spread_deg || !(lam_max > 0) || lam_min < p_.min_information_ratio * lam_max) {
    e.status = EgoVelocityStatus::kDegenerate;
    return e;
  }
  if (dim == 3) {
    e.covariance = s2 * A.inverse();
  } else {
    e.covariance.setZero();
    e.covariance.topLeftCorner<2, 2>() = s2 * Eigen::Matrix2d(A.topLeftCorner<2, 2>()).inverse();
    e.covariance(2, 2) = 1e6;  // unobserved
  }
  e.status = EgoVelocityStatus::kOk;
  e.valid = dim == 3;
  // Radial-speed outputs: inliers in azimuth order, evenly spaced.
  std::vector<int> by_az = inl;
  std::stable_sort(by_az.begin(), by_az.end(), [&](int a, int c) { return az[a] < az[c]; });
  const int m = p_.max_radial_per_scan == 0 ? n : std::min(n, p_.max_radial_per_scan);
  for (int k = 0; k < m; ++k) {
    const int i = by_az[m == 1 ? n / 2 : static_cast<size_t>(std::llround(static_cast<double>(k) * (n - 1) / (m - 1)))];
    RadarVelocityMeasurement r;
    r.stamp_ns = scan.stamp_ns;
    r.seq = scan.seq;
    r.azimuth_rad = az[i];
    r.elevation_rad = el[i];
    r.radial_speed_mps = b[i];
    r.forward_speed_mps = -b[i] / std::cos(az[i]);
    r.doppler_bin = -1;
    r.votes = static_cast<uint16_t>(std::min(n, 65535));
    r.pixels_with_detections = 0;
    r.valid = true;
    r.reason = RadarRejectReason::kNone;
    e.radial.push_back(r);
  }
  return e;
}

}  // namespace roamer::radar
