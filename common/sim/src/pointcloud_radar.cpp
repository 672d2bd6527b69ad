#include "roamer/sim/pointcloud_radar.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "roamer/core/units.h"
#include "roamer/sim/radar_beam_synthesizer.h"
#include "roamer/sim/random.h"

namespace roamer::sim {

namespace {

int Poisson(RandomStream& rng, double mean) {
  // Knuth's product method: fine for the small means used here.
  const double l = std::exp(-mean);
  int k = 0;
  double p = rng.Uniform();
  while (p > l && k < 10000) {
    ++k;
    p *= rng.Uniform();
  }
  return k;
}
}  // namespace

Status PointCloudRadarParams::Validate() const {
  auto bad = [](const char* k, const char* why) { return Status::Error(std::string("pointcloud radar ") + k + ": " + why); };
  if (!(rate_hz > 0)) return bad("rate_hz", "must be > 0");
  if (!(fov_azimuth_half_deg > 0 && fov_azimuth_half_deg < 90)) return bad("fov_azimuth_half_deg", "must be in (0, 90)");
  if (!(fov_elevation_half_deg > 0 && fov_elevation_half_deg < 90)) return bad("fov_elevation_half_deg", "must be in (0, 90)");
  if (!(min_range_m >= 0 && max_range_m > min_range_m)) return bad("max_range_m", "must exceed min_range_m >= 0");
  if (!(range_sigma_m >= 0 && azimuth_sigma_deg >= 0 && elevation_sigma_deg >= 0 && doppler_sigma_mps >= 0 && snr_sigma_db >= 0))
    return bad("*_sigma_*", "must be >= 0");
  if (!(ground_points_per_scan >= 0 && ghost_points_per_scan >= 0)) return bad("*_points_per_scan", "must be >= 0");
  if (max_points <= 0) return bad("max_points", "must be > 0");
  return Status::Ok();
}

PointCloudRadarModel::PointCloudRadarModel(const PointCloudRadarParams& params, const Pose3& T_imu_radar,
                                           const TerrainModel& terrain, const RadarScene& scene, uint64_t seed)
    : params_(params), T_imu_radar_(T_imu_radar), terrain_(terrain), scene_(scene), seed_(seed) {}

uint64_t PointCloudRadarModel::ScanCount(double duration_s) const {
  return static_cast<uint64_t>(std::floor(duration_s * params_.rate_hz + 1e-9)) + 1;
}

RenderedScan PointCloudRadarModel::Render(const TruthState& s, uint64_t index, int64_t stamp_ns) const {
  const PointCloudRadarParams& p = params_;
  RandomStream rng(Mix64(seed_ ^ Mix64(index + 0x9E37)), "pointcloud_radar");
  const RadarKinematics kin = RadarMotion(s, T_imu_radar_);
  const Mat3 R_radar_world = kin.T_world_radar.R.transpose();
  const Vec3 p_world_radar = kin.T_world_radar.p;
  RenderedScan out;
  out.cloud.stamp_ns = stamp_ns;
  out.cloud.seq = static_cast<uint32_t>(index);
  out.v_radar_mps = kin.v_radar_mps;

  auto in_fov = [&](const Vec3& x) {
    const double r = x.norm();
    if (r < p.min_range_m || r > p.max_range_m || x.x() <= 0) return false;
    const double az = std::atan2(x.y(), x.x());
    const double el = std::asin(std::clamp(x.z() / r, -1.0, 1.0));
    return std::abs(az) <= p.fov_azimuth_half_deg * kRadPerDeg && std::abs(el) <= p.fov_elevation_half_deg * kRadPerDeg;
  };
  // One detection of a target at x (radar frame) with radial speed v (noise-free) and RCS σ.
  auto detect = [&](const Vec3& x, double v, double rcs_m2, PointTruth kind) {
    const double r = x.norm();
    const double snr = p.snr_1m2_at_10m_db + 10.0 * std::log10(std::max(rcs_m2, 1e-6)) - 40.0 * std::log10(r / 10.0) +
                       rng.Normal(p.snr_sigma_db);
    const double r_meas = r + rng.Normal(p.range_sigma_m);
    const double az = std::atan2(x.y(), x.x()) + rng.Normal(p.azimuth_sigma_deg * kRadPerDeg);
    const double el = std::asin(std::clamp(x.z() / r, -1.0, 1.0)) + rng.Normal(p.elevation_sigma_deg * kRadPerDeg);
    const double v_meas = v + rng.Normal(p.doppler_sigma_mps);
    if (snr < p.detection_snr_db) return;
    RadarDetection d;
    d.p_radar_m = r_meas * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    d.radial_speed_mps = v_meas;
    d.snr_db = snr;
    out.cloud.points.push_back(d);
    out.truth.push_back(kind);
  };

  for (const StaticReflector& o : scene_.reflectors()) {
    const Vec3 x = R_radar_world * (o.p_world_m - p_world_radar);
    if (!in_fov(x)) continue;
    detect(x, -x.normalized().dot(kin.v_radar_mps), o.rcs_m2, PointTruth::kStatic);
  }
  // Ground clutter on the terrain: azimuth uniform in the FOV about the radar's heading projected
  // on the ground, ground range uniform.
  const Vec3 fwd_world = kin.T_world_radar.R.col(0);
  const double heading = std::atan2(fwd_world.y(), fwd_world.x());
  const int n_ground = Poisson(rng, p.ground_points_per_scan);
  for (int k = 0; k < n_ground; ++k) {
    const double a = heading + rng.Uniform(-1.0, 1.0) * p.fov_azimuth_half_deg * kRadPerDeg;
    const double g = rng.Uniform(p.min_range_m + 2.0, p.max_range_m * 0.6);
    Vec3 w(p_world_radar.x() + g * std::cos(a), p_world_radar.y() + g * std::sin(a), 0.0);
    w.z() = terrain_.Height(w.x(), w.y());
    const Vec3 x = R_radar_world * (w - p_world_radar);
    if (!in_fov(x)) continue;
    detect(x, -x.normalized().dot(kin.v_radar_mps), std::pow(10.0, p.ground_rcs_dbsm / 10.0), PointTruth::kGround);
  }
  for (const MovingReflector& m : scene_.movers()) {
    if (s.t_s < m.t_start_s || s.t_s > m.t_end_s) continue;
    const Vec3 pw = m.p0_world_m + (s.t_s - m.t_start_s) * m.v_world_mps;
    const Vec3 x = R_radar_world * (pw - p_world_radar);
    if (!in_fov(x)) continue;
    const Vec3 u = x.normalized();
    detect(x, u.dot(R_radar_world * m.v_world_mps - kin.v_radar_mps), m.rcs_m2, PointTruth::kMover);
  }
  const int n_ghost = Poisson(rng, p.ghost_points_per_scan);
  for (int k = 0; k < n_ghost; ++k) {
    const double r = rng.Uniform(p.min_range_m, p.max_range_m * 0.5);
    const double az = rng.Uniform(-1.0, 1.0) * p.fov_azimuth_half_deg * kRadPerDeg;
    const double el = rng.Uniform(-1.0, 1.0) * p.fov_elevation_half_deg * kRadPerDeg;
    RadarDetection d;
    d.p_radar_m = r * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    d.radial_speed_mps = rng.Uniform(-p.ghost_speed_max_mps, p.ghost_speed_max_mps);
    d.snr_db = p.detection_snr_db + rng.Exponential(4.0);
    out.cloud.points.push_back(d);
    out.truth.push_back(PointTruth::kGhost);
  }
  if (out.cloud.points.size() > static_cast<size_t>(p.max_points)) {
    std::vector<size_t> order(out.cloud.points.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return out.cloud.points[a].snr_db > out.cloud.points[b].snr_db; });
    order.resize(p.max_points);
    std::sort(order.begin(), order.end());
    RenderedScan kept;
    kept.cloud.stamp_ns = stamp_ns;
    kept.cloud.seq = out.cloud.seq;
    kept.v_radar_mps = out.v_radar_mps;
    for (size_t i : order) {
      kept.cloud.points.push_back(out.cloud.points[i]);
      kept.truth.push_back(out.truth[i]);
    }
    return kept;
  }
  return out;
}

}  // namespace roamer::sim
