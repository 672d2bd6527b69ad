#include "roamer/sim/drive.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "roamer/sim/cubic_spline.h"

namespace roamer::sim {
namespace {

constexpr double kTruthGridS = 1.0 / 400.0;  // time grid of the truth splines [s]
constexpr double kPathStepM = 0.1;           // arc-length step of the path samples [m]
constexpr double kRestSpeedMps = 0.05;       // below this the vehicle counts as at rest

struct Pt {
  double x = 0.0, y = 0.0;
};

// Centripetal Catmull-Rom (Barry–Goldman) through the waypoints; ends extended linearly.
// `wp_dense` receives the index of each waypoint in the returned polyline.
std::vector<Pt> CatmullRom(const std::vector<Pt>& wp, double spacing, std::vector<size_t>* wp_dense) {
  const size_t n = wp.size();
  std::vector<Pt> ext;
  ext.push_back({2 * wp[0].x - wp[1].x, 2 * wp[0].y - wp[1].y});
  ext.insert(ext.end(), wp.begin(), wp.end());
  ext.push_back({2 * wp[n - 1].x - wp[n - 2].x, 2 * wp[n - 1].y - wp[n - 2].y});
  std::vector<Pt> out;
  wp_dense->assign(n, 0);
  auto knot = [](const Pt& a, const Pt& b) { return std::sqrt(std::hypot(b.x - a.x, b.y - a.y)); };
  for (size_t seg = 0; seg + 1 < n; ++seg) {
    const Pt& p0 = ext[seg];
    const Pt& p1 = ext[seg + 1];
    const Pt& p2 = ext[seg + 2];
    const Pt& p3 = ext[seg + 3];
    const double t0 = 0.0, t1 = t0 + knot(p0, p1), t2 = t1 + knot(p1, p2), t3 = t2 + knot(p2, p3);
    const double chord = std::hypot(p2.x - p1.x, p2.y - p1.y);
    const int steps = std::max(2, static_cast<int>(std::ceil(chord / spacing)));
    (*wp_dense)[seg] = out.size();
    for (int k = 0; k < steps; ++k) {
      const double t = t1 + (t2 - t1) * k / steps;
      auto lerp = [](const Pt& a, const Pt& b, double ta, double tb, double t) {
        const double w = (t - ta) / (tb - ta);
        return Pt{a.x + w * (b.x - a.x), a.y + w * (b.y - a.y)};
      };
      const Pt a1 = lerp(p0, p1, t0, t1, t), a2 = lerp(p1, p2, t1, t2, t), a3 = lerp(p2, p3, t2, t3, t);
      const Pt b1 = lerp(a1, a2, t0, t2, t), b2 = lerp(a2, a3, t1, t3, t);
      out.push_back(lerp(b1, b2, t1, t2, t));
    }
  }
  (*wp_dense)[n - 1] = out.size();
  out.push_back(wp[n - 1]);
  return out;
}

// Resamples a polyline every `step` metres of arc length; maps the given indices along.
std::vector<Pt> ResampleByLength(const std::vector<Pt>& poly, double step, std::vector<size_t>* idx) {
  std::vector<double> cum(poly.size(), 0.0);
  for (size_t i = 1; i < poly.size(); ++i)
    cum[i] = cum[i - 1] + std::hypot(poly[i].x - poly[i - 1].x, poly[i].y - poly[i - 1].y);
  const double total = cum.back();
  const size_t m = static_cast<size_t>(std::floor(total / step)) + 1;
  std::vector<Pt> out;
  out.reserve(m + 1);
  size_t j = 0;
  for (size_t k = 0; k < m; ++k) {
    const double s = k * step;
    while (j + 2 < poly.size() && cum[j + 1] < s) ++j;
    const double seg = cum[j + 1] - cum[j];
    const double w = seg > 0 ? std::clamp((s - cum[j]) / seg, 0.0, 1.0) : 0.0;
    out.push_back({poly[j].x + w * (poly[j + 1].x - poly[j].x), poly[j].y + w * (poly[j + 1].y - poly[j].y)});
  }
  if (total - (m - 1) * step > 0.5 * step) out.push_back(poly.back());
  else out.back() = poly.back();
  for (size_t& i : *idx) i = std::min(out.size() - 1, static_cast<size_t>(std::llround(cum[i] / step)));
  return out;
}

// Gaussian smoothing with odd reflection at the ends, which keeps the end points and the end
// directions (a straight line is invariant).
std::vector<Pt> SmoothPath(const std::vector<Pt>& p, double sigma_samples) {
  if (sigma_samples < 0.5) return p;
  const long n = static_cast<long>(p.size());
  const long half = static_cast<long>(std::ceil(3.0 * sigma_samples));
  std::vector<double> w(2 * half + 1);
  double wsum = 0.0;
  for (long k = -half; k <= half; ++k) {
    w[k + half] = std::exp(-0.5 * (k / sigma_samples) * (k / sigma_samples));
    wsum += w[k + half];
  }
  auto at = [&](long j) -> Pt {
    if (j < 0) return {2 * p[0].x - p[-j].x, 2 * p[0].y - p[-j].y};
    if (j >= n) {
      const long r = 2 * (n - 1) - j;
      return {2 * p[n - 1].x - p[r].x, 2 * p[n - 1].y - p[r].y};
    }
    return p[j];
  };
  std::vector<Pt> out(p.size());
  for (long i = 0; i < n; ++i) {
    double sx = 0.0, sy = 0.0;
    for (long k = -half; k <= half; ++k) {
      const long j = std::clamp(i + k, -(n - 1), 2 * (n - 1));
      const Pt q = at(j);
      sx += w[k + half] * q.x;
      sy += w[k + half] * q.y;
    }
    out[i] = {sx / wsum, sy / wsum};
  }
  return out;
}

// r(u) = (x(u), y(u)), u the sample index of the smoothed path; arc length by Gauss–Legendre.
class PathCurve {
 public:
  explicit PathCurve(const std::vector<Pt>& p) {
    std::vector<double> xs, ys;
    for (const Pt& q : p) {
      xs.push_back(q.x);
      ys.push_back(q.y);
    }
    x_ = UniformCubicSpline(0.0, 1.0, xs);
    y_ = UniformCubicSpline(0.0, 1.0, ys);
    u_max_ = static_cast<double>(p.size() - 1);
    cum_.assign(p.size(), 0.0);
    for (size_t i = 1; i < p.size(); ++i) cum_[i] = cum_[i - 1] + Integral(i - 1.0, static_cast<double>(i));
  }
  double length() const { return cum_.back(); }
  double u_max() const { return u_max_; }
  double Speed(double u) const { return std::hypot(x_.At(u).df, y_.At(u).df); }
  double ArcLength(double u) const {
    u = std::clamp(u, 0.0, u_max_);
    const size_t i = std::min(static_cast<size_t>(u), cum_.size() - 2);
    return cum_[i] + Integral(static_cast<double>(i), u);
  }
  double UAtS(double s) const {
    s = std::clamp(s, 0.0, length());
    // Bracket by the table, then Newton on the smooth arc-length function.
    const size_t i = static_cast<size_t>(std::upper_bound(cum_.begin(), cum_.end(), s) - cum_.begin());
    const size_t lo = i == 0 ? 0 : std::min(i - 1, cum_.size() - 2);
    double u = lo + (s - cum_[lo]) / std::max(1e-9, cum_[lo + 1] - cum_[lo]);
    for (int it = 0; it < 4; ++it) {
      const double sp = Speed(u);
      if (!(sp > 1e-9)) break;
      const double du = (ArcLength(u) - s) / sp;
      u = std::clamp(u - du, 0.0, u_max_);
      if (std::abs(du) < 1e-12) break;
    }
    return u;
  }
  Pt Point(double u) const { return {x_.At(u).f, y_.At(u).f}; }
  /// Unit tangent course angle and signed curvature [1/m] at u.
  void CourseCurvature(double u, double* course, double* kappa) const {
    const auto ex = x_.At(std::clamp(u, 0.0, u_max_)), ey = y_.At(std::clamp(u, 0.0, u_max_));
    const double dx = ex.df, dy = ey.df, ddx = ex.d2f, ddy = ey.d2f;
    const double sp = std::hypot(dx, dy);
    *course = std::atan2(dy, dx);
    *kappa = (dx * ddy - dy * ddx) / (sp * sp * sp);
  }

 private:
  double Integral(double a, double b) const {
    static const double kNodes[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    static const double kWeights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) sum += kWeights[k] * Speed(0.5 * (a + b) + 0.5 * (b - a) * kNodes[k]);
    return 0.5 * (b - a) * sum;
  }
  UniformCubicSpline x_, y_;
  double u_max_ = 0.0;
  std::vector<double> cum_;
};

class SplineTruth : public TruthTrajectory {
 public:
  SplineTruth(double duration_s, double gravity, UniformCubicSpline x, UniformCubicSpline y,
              UniformCubicSpline z, UniformCubicSpline roll, UniformCubicSpline pitch,
              UniformCubicSpline yaw)
      : duration_s_(duration_s), g_(gravity), x_(std::move(x)), y_(std::move(y)), z_(std::move(z)),
        roll_(std::move(roll)), pitch_(std::move(pitch)), yaw_(std::move(yaw)) {}

  TruthState At(double t_s) const override {
    TruthState s;
    s.t_s = t_s;
    const auto ex = x_.At(t_s), ey = y_.At(t_s), ez = z_.At(t_s);
    const auto er = roll_.At(t_s), ep = pitch_.At(t_s), eyaw = yaw_.At(t_s);
    s.T_world_imu.R = FromRollPitchYaw(er.f, ep.f, eyaw.f);
    s.T_world_imu.p = Vec3(ex.f, ey.f, ez.f);
    s.v_world_mps = Vec3(ex.df, ey.df, ez.df);
    s.a_world_mps2 = Vec3(ex.d2f, ey.d2f, ez.d2f);
    // Body rate of R = Rz(ψ) Ry(θ) Rx(φ): ω_b = [φ̇ − ψ̇ sθ; θ̇ cφ + ψ̇ sφ cθ; −θ̇ sφ + ψ̇ cφ cθ].
    const double sr = std::sin(er.f), cr = std::cos(er.f), sp = std::sin(ep.f), cp = std::cos(ep.f);
    s.omega_imu_radps = Vec3(er.df - eyaw.df * sp, ep.df * cr + eyaw.df * sr * cp,
                             -ep.df * sr + eyaw.df * cr * cp);
    s.specific_force_imu_mps2 = s.T_world_imu.R.transpose() * (s.a_world_mps2 + Vec3(0.0, 0.0, g_));
    return s;
  }
  double duration_s() const override { return duration_s_; }

 private:
  double duration_s_;
  double g_;
  UniformCubicSpline x_, y_, z_, roll_, pitch_, yaw_;
};

// Raised-cosine (Hann) window smoothing of a uniformly sampled signal, zero outside.
std::vector<double> HannSmooth(const std::vector<double>& v, double width_s, double dt) {
  const long half = static_cast<long>(std::round(0.5 * width_s / dt));
  if (half < 1) return v;
  std::vector<double> w(2 * half + 1);
  double wsum = 0.0;
  for (long k = -half; k <= half; ++k) {
    w[k + half] = 0.5 * (1.0 + std::cos(M_PI * k / (half + 1.0)));
    wsum += w[k + half];
  }
  const long n = static_cast<long>(v.size());
  std::vector<double> out(v.size(), 0.0);
  for (long i = 0; i < n; ++i) {
    double s = 0.0;
    for (long k = -half; k <= half; ++k) {
      const long j = i + k;
      if (j >= 0 && j < n) s += w[k + half] * v[j];
    }
    out[i] = s / wsum;
  }
  return out;
}

// Damped second-order follower x'' = ω²(u − x) + 2ζω(u' − x'), RK4 on the grid with the input
// interpolated linearly: the suspension of one body axis.
std::vector<double> Suspension(const std::vector<double>& u, double dt, double hz, double zeta) {
  const size_t n = u.size();
  std::vector<double> du(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = std::min(n - 1, i + 1);
    du[i] = (u[b] - u[a]) / ((b - a) * dt);
  }
  const double w = 2.0 * M_PI * hz;
  std::vector<double> x(n, 0.0);
  double pos = u[0], vel = 0.0;
  x[0] = pos;
  auto f = [&](double p, double v, double ui, double dui, double* dp, double* dv) {
    *dp = v;
    *dv = w * w * (ui - p) + 2.0 * zeta * w * (dui - v);
  };
  for (size_t i = 0; i + 1 < n; ++i) {
    const double um = 0.5 * (u[i] + u[i + 1]), dum = 0.5 * (du[i] + du[i + 1]);
    double k1p, k1v, k2p, k2v, k3p, k3v, k4p, k4v;
    f(pos, vel, u[i], du[i], &k1p, &k1v);
    f(pos + 0.5 * dt * k1p, vel + 0.5 * dt * k1v, um, dum, &k2p, &k2v);
    f(pos + 0.5 * dt * k2p, vel + 0.5 * dt * k2v, um, dum, &k3p, &k3v);
    f(pos + dt * k3p, vel + dt * k3v, u[i + 1], du[i + 1], &k4p, &k4v);
    pos += dt / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
    vel += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    x[i + 1] = pos;
  }
  return x;
}

}  // namespace

struct Drive::Impl {
  ScenarioParams scenario;
  uint64_t seed = 0;
  double gravity = 9.80665;
  std::unique_ptr<ProceduralTerrain> terrain;
  std::unique_ptr<PathCurve> path;
  std::unique_ptr<SplineTruth> truth;
  double duration_s = 0.0;
  std::vector<double> s_grid;  // arc length at each truth grid time
  std::vector<double> v_grid;  // path speed at each truth grid time
  DriveStats stats;

  double Interp(const std::vector<double>& a, double t_s) const {
    const double u = std::clamp(t_s / kTruthGridS, 0.0, static_cast<double>(a.size() - 1));
    const size_t i = std::min(static_cast<size_t>(u), a.size() - 2);
    const double w = u - i;
    return a[i] + w * (a[i + 1] - a[i]);
  }
};

Result<Drive> Drive::Build(const ScenarioParams& sc, const VehicleParams& vehicle, uint64_t seed) {
  if (Status s = sc.Validate(); !s) return Result<Drive>::Error("scenario '" + sc.name + "': " + s.reason);
  if (!(vehicle.gravity_mps2 > 0.0)) return Result<Drive>::Error("vehicle gravity must be > 0");
  auto impl = std::make_shared<Impl>();
  impl->scenario = sc;
  impl->seed = seed;
  impl->gravity = vehicle.gravity_mps2;
  impl->terrain = std::make_unique<ProceduralTerrain>(sc.terrain, seed);
  const DynamicsParams& dyn = sc.dynamics;

  // 1. Path.
  std::vector<Pt> wp;
  for (const RouteWaypoint& w : sc.route) wp.push_back({w.x_m, w.y_m});
  std::vector<size_t> wp_idx;
  const std::vector<Pt> dense = CatmullRom(wp, 0.02, &wp_idx);
  const std::vector<Pt> uniform = ResampleByLength(dense, kPathStepM, &wp_idx);
  if (uniform.size() < 20) return Result<Drive>::Error("route shorter than 2 m");
  impl->path = std::make_unique<PathCurve>(SmoothPath(uniform, dyn.path_smoothing_m / kPathStepM));
  const PathCurve& path = *impl->path;
  const double length = path.length();
  std::vector<double> wp_s;
  for (size_t i : wp_idx) wp_s.push_back(path.ArcLength(static_cast<double>(i)));

  // 2. Speed over arc length: target, curvature cap, stops, accel/brake passes.
  const size_t ns = static_cast<size_t>(std::ceil(length / kPathStepM)) + 1;
  const double ds = length / (ns - 1);
  std::vector<double> v(ns, 0.0);
  std::vector<double> hold(ns, 0.0);
  size_t seg = 0;
  for (size_t i = 0; i < ns; ++i) {
    const double s = i * ds;
    while (seg + 2 < wp_s.size() && s > wp_s[seg + 1]) ++seg;
    const double span = std::max(1e-9, wp_s[seg + 1] - wp_s[seg]);
    const double w = std::clamp((s - wp_s[seg]) / span, 0.0, 1.0);
    // A waypoint with speed 0 (start, stop, finish) does not drag the whole segment's target
    // down: its stop is enforced by the accel/brake passes below.
    double va = sc.route[seg].speed_mps, vb = sc.route[seg + 1].speed_mps;
    if (va <= 0.0) va = vb;
    if (vb <= 0.0) vb = va;
    if (va <= 0.0) {
      return Result<Drive>::Error("route." + sc.route[seg + 1].name + ": no speed on the segment from route." +
                                  sc.route[seg].name);
    }
    const double target = (1.0 - w) * va + w * vb;
    double course, kappa;
    path.CourseCurvature(path.UAtS(s), &course, &kappa);
    const double cap = std::sqrt(dyn.max_lat_accel_mps2 / std::max(1e-6, std::abs(kappa)));
    v[i] = std::min(target, cap);
  }
  v.front() = 0.0;
  v.back() = 0.0;
  for (size_t k = 1; k + 1 < sc.route.size(); ++k) {
    if (sc.route[k].stop_s <= 0.0) continue;
    const size_t i = std::min(ns - 1, static_cast<size_t>(std::llround(wp_s[k] / ds)));
    v[i] = 0.0;
    // The window smoothing below eats half a window on each side of a hold: pad by one window so
    // the vehicle stands still for the full stop_s.
    hold[i] = sc.route[k].stop_s + dyn.speed_smoothing_s;
  }
  for (size_t i = 1; i < ns; ++i) v[i] = std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * dyn.max_accel_mps2 * ds));
  for (size_t i = ns - 1; i-- > 0;) v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * dyn.max_decel_mps2 * ds));

  // Time at each arc-length sample, then the raw speed on the uniform time grid.
  const double lead_s = sc.initial_rest_s + 0.5 * dyn.speed_smoothing_s;
  std::vector<double> t_at(ns, 0.0);
  std::vector<double> t_hold_end(ns, 0.0);
  double t = lead_s;
  for (size_t i = 0; i < ns; ++i) {
    if (i > 0) {
      const double vm = v[i - 1] + v[i];
      if (vm <= 1e-9) return Result<Drive>::Error("speed profile stalls at s = " + std::to_string(i * ds) + " m");
      t += 2.0 * ds / vm;
    }
    t_at[i] = t;
    t += hold[i];
    t_hold_end[i] = t;
  }
  const double motion_end = t;
  const double duration = motion_end + sc.final_rest_s + 0.5 * dyn.speed_smoothing_s;
  const size_t nt = static_cast<size_t>(std::ceil(duration / kTruthGridS)) + 1;
  std::vector<double> v_raw(nt, 0.0);
  size_t j = 0;
  for (size_t k = 0; k < nt; ++k) {
    const double tk = k * kTruthGridS;
    if (tk <= lead_s || tk >= motion_end) continue;
    while (j + 1 < ns && t_at[j + 1] <= tk) ++j;
    if (tk <= t_hold_end[j] || j + 1 >= ns) {
      v_raw[k] = v[j];  // at sample j (holding there if it is a stop, where v[j] = 0)
      continue;
    }
    const double w = (tk - t_hold_end[j]) / std::max(1e-12, t_at[j + 1] - t_hold_end[j]);
    v_raw[k] = (1.0 - w) * v[j] + w * v[j + 1];
  }
  std::vector<double> v_t = HannSmooth(v_raw, dyn.speed_smoothing_s, kTruthGridS);
  std::vector<double> s_t(nt, 0.0);
  for (size_t k = 1; k < nt; ++k) s_t[k] = s_t[k - 1] + 0.5 * (v_t[k - 1] + v_t[k]) * kTruthGridS;
  // Land exactly on the route end (the raw time law is a piecewise-linear approximation).
  const double scale = length / s_t.back();
  for (size_t k = 0; k < nt; ++k) {
    s_t[k] = std::min(length, s_t[k] * scale);
    v_t[k] *= scale;
  }

  // 3. Body: course, sideslip, ground plane under the wheels, suspension.
  std::vector<double> xs(nt), ys(nt), yaw(nt), u_heave(nt), u_pitch(nt), u_roll(nt);
  double prev_course = 0.0, unwrap = 0.0;
  for (size_t k = 0; k < nt; ++k) {
    const double u = path.UAtS(s_t[k]);
    const Pt p = path.Point(u);
    double course, kappa;
    path.CourseCurvature(u, &course, &kappa);
    if (k > 0) {
      double d = course - prev_course;
      while (d > M_PI) d -= 2 * M_PI, unwrap -= 2 * M_PI;
      while (d < -M_PI) d += 2 * M_PI, unwrap += 2 * M_PI;
    }
    prev_course = course;
    const size_t a = k == 0 ? 0 : k - 1, b = std::min(nt - 1, k + 1);
    const double a_long = (v_t[b] - v_t[a]) / ((b - a) * kTruthGridS);
    const double a_lat = v_t[k] * v_t[k] * kappa;
    const double beta = std::clamp(dyn.sideslip_per_lat_accel * a_lat, -0.15, 0.15);
    xs[k] = p.x;
    ys[k] = p.y;
    yaw[k] = course + unwrap + beta;
    const double c = std::cos(yaw[k]), s = std::sin(yaw[k]);
    const double hl = 0.5 * dyn.wheelbase_m, ht = 0.5 * dyn.track_m;
    auto H = [&](double fwd, double left) {
      return impl->terrain->Height(p.x + fwd * c - left * s, p.y + fwd * s + left * c);
    };
    const double fl = H(hl, ht), fr = H(hl, -ht), rl = H(-hl, ht), rr = H(-hl, -ht);
    u_heave[k] = 0.25 * (fl + fr + rl + rr) + dyn.imu_height_m;
    // Positive pitch is nose down (Ry), positive roll is left side up (Rx).
    u_pitch[k] = std::atan2(0.5 * ((rl + rr) - (fl + fr)), dyn.wheelbase_m) - dyn.pitch_per_long_accel * a_long;
    u_roll[k] = std::atan2(0.5 * ((fl + rl) - (fr + rr)), dyn.track_m) - dyn.roll_per_lat_accel * a_lat;
  }
  std::vector<double> zs = Suspension(u_heave, kTruthGridS, dyn.heave_hz, dyn.damping_ratio);
  std::vector<double> pitch = Suspension(u_pitch, kTruthGridS, dyn.pitch_hz, dyn.damping_ratio);
  std::vector<double> roll = Suspension(u_roll, kTruthGridS, dyn.roll_hz, dyn.damping_ratio);

  // 4. Truth splines.
  const double t_end = (nt - 1) * kTruthGridS;
  impl->truth = std::make_unique<SplineTruth>(
      t_end, impl->gravity, UniformCubicSpline(0.0, kTruthGridS, xs), UniformCubicSpline(0.0, kTruthGridS, ys),
      UniformCubicSpline(0.0, kTruthGridS, zs), UniformCubicSpline(0.0, kTruthGridS, roll),
      UniformCubicSpline(0.0, kTruthGridS, pitch), UniformCubicSpline(0.0, kTruthGridS, yaw));
  impl->duration_s = t_end;
  impl->s_grid = s_t;
  impl->v_grid = v_t;

  // Statistics from the truth itself.
  DriveStats& st = impl->stats;
  st.duration_s = t_end;
  st.min_height_m = 1e300;
  st.max_height_m = -1e300;
  st.ride_height_min_m = 1e300;
  st.ride_height_max_m = -1e300;
  size_t rest = 0;
  double vert2 = 0.0;
  Vec3 p_prev = impl->truth->At(0.0).T_world_imu.p;
  for (size_t k = 0; k < nt; ++k) {
    const TruthState ts = impl->truth->At(k * kTruthGridS);
    const double speed = ts.v_world_mps.norm();
    st.top_speed_mps = std::max(st.top_speed_mps, speed);
    if (speed < kRestSpeedMps) ++rest;
    st.distance_m += (ts.T_world_imu.p - p_prev).norm();
    p_prev = ts.T_world_imu.p;
    vert2 += ts.a_world_mps2.z() * ts.a_world_mps2.z();
    const Vec3 rpy = RollPitchYaw(ts.T_world_imu.R);
    st.max_abs_roll_rad = std::max(st.max_abs_roll_rad, std::abs(rpy.x()));
    st.max_abs_pitch_rad = std::max(st.max_abs_pitch_rad, std::abs(rpy.y()));
    st.min_height_m = std::min(st.min_height_m, ts.T_world_imu.p.z());
    st.max_height_m = std::max(st.max_height_m, ts.T_world_imu.p.z());
    const double ride = ts.T_world_imu.p.z() - impl->terrain->Height(ts.T_world_imu.p.x(), ts.T_world_imu.p.y());
    st.ride_height_min_m = std::min(st.ride_height_min_m, ride);
    st.ride_height_max_m = std::max(st.ride_height_max_m, ride);
    double course, kappa;
    path.CourseCurvature(path.UAtS(s_t[k]), &course, &kappa);
    st.max_lat_accel_mps2 = std::max(st.max_lat_accel_mps2, std::abs(v_t[k] * v_t[k] * kappa));
  }
  st.rest_share = static_cast<double>(rest) / nt;
  st.rms_vert_accel_mps2 = std::sqrt(vert2 / nt);
  const Vec3 p0 = impl->truth->At(0.0).T_world_imu.p, p1 = impl->truth->At(t_end).T_world_imu.p;
  st.end_to_start_m = std::hypot(p1.x() - p0.x(), p1.y() - p0.y());
  return Result<Drive>::Ok(Drive(std::move(impl)));
}

const TerrainModel& Drive::terrain() const { return *impl_->terrain; }
const ProceduralTerrain& Drive::procedural_terrain() const { return *impl_->terrain; }
const TruthTrajectory& Drive::truth() const { return *impl_->truth; }
double Drive::duration_s() const { return impl_->duration_s; }
int64_t Drive::t0_ns() const { return impl_->scenario.t0_ns; }
double Drive::gravity_mps2() const { return impl_->gravity; }
uint64_t Drive::seed() const { return impl_->seed; }
const ScenarioParams& Drive::scenario() const { return impl_->scenario; }
DriveStats Drive::Stats() const { return impl_->stats; }
double Drive::SpeedAt(double t_s) const { return impl_->Interp(impl_->v_grid, t_s); }
double Drive::DistanceAt(double t_s) const { return impl_->Interp(impl_->s_grid, t_s); }

double Drive::RoughnessAt(double t_s) const {
  const Vec3 p = impl_->truth->At(t_s).T_world_imu.p;
  return impl_->terrain->Roughness(p.x(), p.y());
}

std::vector<Vec3> Drive::route_polyline() const {
  const PathCurve& path = *impl_->path;
  const double length = path.length();
  const size_t n = static_cast<size_t>(std::ceil(length)) + 1;
  std::vector<Vec3> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Pt p = path.Point(path.UAtS(length * i / (n - 1)));
    out.emplace_back(p.x, p.y, impl_->terrain->Height(p.x, p.y));
  }
  return out;
}

}  // namespace roamer::sim
