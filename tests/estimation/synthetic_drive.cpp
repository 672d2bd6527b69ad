#include "synthetic_drive.h"

#include <algorithm>
#include <cmath>

namespace roamer::smoother_test {

namespace {

/// Smootherstep S(x) = 6x⁵ − 15x⁴ + 10x³ on [0, 1] (C² at both ends).
double Smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}
/// ∫₀ˣ S(u) du, continued linearly (slope 1) past 1.
double SmoothIntegral(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 0.5 + (x - 1.0);
  return x * x * x * x * (x * (x - 3.0) + 2.5);
}

constexpr double kH = 5e-4;

}  // namespace

double AnalyticDrive::Tau(double t) const {
  const double t0 = spec_.rest_s;
  double tau = spec_.cruise_mps * spec_.ramp_s * SmoothIntegral((t - t0) / spec_.ramp_s);
  // Speed modulation after the ramp: ±0.375 m/s around cruise.
  const double t1 = t0 + spec_.ramp_s;
  tau += 1.5 * std::sin(0.25 * (t - t1)) * Smooth((t - t1) / 3.0);
  if (spec_.stop_at_s > 0.0) {
    // Stop: τ(t) frozen smoothly over 4 s from stop_at_s: τ(t) = τ(ts) + ∫ speed·(1 − S).
    const double ts = spec_.stop_at_s, tr = 4.0;
    if (t > ts) {
      // Approximate the braking by evaluating the pre-stop τ on a time warped to slow down:
      // t' = ts + tr·(x − ∫₀ˣ S) with x = (t − ts)/tr (t' stops advancing once x ≥ 1).
      const double x = std::min((t - ts) / tr, 1.0);
      const double warped = ts + tr * (x - SmoothIntegral(x));
      DriveSpec s = spec_;
      s.stop_at_s = -1.0;
      return AnalyticDrive(s).Tau(warped);
    }
  }
  return tau;
}

Vec3 AnalyticDrive::Position(double t) const {
  const double tau = Tau(t);
  Vec3 p(tau + 15.0 * std::sin(tau / 25.0), 30.0 * std::sin(tau / 45.0),
         1.5 * std::sin(tau / 30.0) + 0.5 * std::sin(tau / 11.0));
  // Bumps scale with the path speed so there are none at rest.
  const double speed = (Tau(t + kH) - Tau(t - kH)) / (2 * kH);
  // Smooth (C²) in the speed so the acceleration the IMU sees has no hidden impulse.
  p.z() += spec_.bump_m * Smooth(speed / 2.0) * std::sin(2.0 * M_PI * 2.5 * t);
  return p;
}

Mat3 AnalyticDrive::Rotation(double t) const {
  const double tau = Tau(t);
  const double dx = 1.0 + 0.6 * std::cos(tau / 25.0);
  const double dy = (30.0 / 45.0) * std::cos(tau / 45.0);
  const double dz = (1.5 / 30.0) * std::cos(tau / 30.0) + (0.5 / 11.0) * std::cos(tau / 11.0);
  const double speed = (Tau(t + kH) - Tau(t - kH)) / (2 * kH);
  const double still = Smooth(speed / 2.0);
  const double yaw = std::atan2(dy, dx) + spec_.crab_rad * still * std::sin(0.5 * t);
  const double pitch = -std::atan2(dz, std::hypot(dx, dy)) + 0.01 * still * std::sin(2.1 * t);
  const double roll = 0.02 * still * std::sin(1.3 * t) + 0.003 * still * std::sin(2.0 * M_PI * 2.0 * t);
  return FromRollPitchYaw(roll + spec_.tilt_rpy_rad.x(), pitch + spec_.tilt_rpy_rad.y(),
                          yaw + spec_.tilt_rpy_rad.z());
}

TruthSample AnalyticDrive::At(double t) const {
  TruthSample s;
  s.t_s = t;
  s.T_world_imu.R = Rotation(t);
  s.T_world_imu.p = Position(t);
  const Vec3 pp = Position(t + kH), pm = Position(t - kH);
  s.v_world = (pp - pm) / (2 * kH);
  s.a_world = (pp - 2.0 * s.T_world_imu.p + pm) / (kH * kH);
  s.omega_imu = LogSO3(Rotation(t - kH).transpose() * Rotation(t + kH)) / (2 * kH);
  return s;
}

SyntheticData Generate(const AnalyticDrive& drive, const VehicleParams& vehicle,
                       const NoiseSpec& noise, double duration_s, uint32_t seed) {
  SyntheticData d;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss3 = [&](double sigma) -> Vec3 { return Vec3(n01(rng), n01(rng), n01(rng)) * sigma; };
  const double dt = 1.0 / vehicle.imu.rate_hz;
  const Vec3 g(0.0, 0.0, -noise.gravity_mps2);
  const int n_imu = static_cast<int>(std::floor(duration_s / dt)) + 1;
  d.truth.reserve(n_imu);
  d.imu.reserve(n_imu);
  for (int k = 0; k < n_imu; ++k) {
    const double t = k * dt;
    TruthSample ts = drive.At(t);
    ImuSample s;
    s.stamp_ns = StampOf(t);
    s.seq = static_cast<uint32_t>(k);
    s.accel_mps2 = ts.T_world_imu.R.transpose() * (ts.a_world - g) + noise.accel_bias_mps2 +
                   gauss3(noise.accel_sigma_mps2);
    s.gyro_radps = ts.omega_imu + noise.gyro_bias_radps + gauss3(noise.gyro_sigma_radps);
    d.truth.push_back(ts);
    d.imu.push_back(s);
  }
  // LiDAR: 10 Hz, offset 33 ms from the IMU grid, relative pose with noise.
  const double lidar_period = 1.0 / vehicle.lidar_rate_hz;
  Mat6 cov = Mat6::Zero();
  cov.topLeftCorner<3, 3>().diagonal().setConstant(noise.lidar_rot_sigma_rad * noise.lidar_rot_sigma_rad);
  cov.bottomRightCorner<3, 3>().diagonal().setConstant(noise.lidar_trans_sigma_m * noise.lidar_trans_sigma_m);
  uint32_t lseq = 0;
  for (double t = 0.033; t + lidar_period <= duration_s; t += lidar_period) {
    const TruthSample a = drive.At(t), b = drive.At(t + lidar_period);
    LidarOdometryMeasurement m;
    m.stamp_prev_ns = StampOf(t);
    m.stamp_ns = StampOf(t + lidar_period);
    m.seq = lseq++;
    Pose3 rel = a.T_world_imu.Inverse() * b.T_world_imu;
    Vec6 xi;
    xi << gauss3(noise.lidar_rot_sigma_rad), gauss3(noise.lidar_trans_sigma_m);
    rel = rel * ExpSE3(xi);
    m.T_prev_curr = rel;
    m.covariance = cov;
    d.lidar.push_back(m);
  }
  // Radar: the sweep's beams, Doppler of the radar's own velocity along each beam.
  const RadarSweep& sw = vehicle.radar_sweep;
  const Pose3& T_ir = vehicle.T_imu_radar;
  uint64_t beam = 0;
  for (double t = 0.004; t <= duration_s; t += sw.beam_period_s, ++beam) {
    const TruthSample ts = drive.At(t);
    RadarVelocityMeasurement m;
    m.stamp_ns = StampOf(t);
    m.seq = static_cast<uint32_t>(beam);
    m.azimuth_rad = sw.AzimuthOfBeam(beam);
    m.elevation_rad = sw.elevation_rad;
    const Vec3 v_imu = ts.T_world_imu.R.transpose() * ts.v_world;
    const Vec3 v_radar = T_ir.R.transpose() * (v_imu + ts.omega_imu.cross(T_ir.p));
    const Vec3 u = RadarBearing(m.azimuth_rad, m.elevation_rad);
    m.radial_speed_mps = -u.dot(v_radar) + noise.radar_sigma_mps * n01(rng);
    m.forward_speed_mps = -m.radial_speed_mps / std::cos(m.azimuth_rad);
    m.valid = true;
    m.votes = 8;
    m.pixels_with_detections = 12;
    d.radar.push_back(m);
  }
  return d;
}

std::vector<StreamItem> MakeStream(const SyntheticData& d, double lidar_latency_s,
                                   double radar_latency_s) {
  std::vector<StreamItem> out;
  out.reserve(d.imu.size() + d.lidar.size() + d.radar.size());
  for (const auto& s : d.imu) {
    StreamItem it{StreamItem::kImu, s.stamp_ns, s, {}, {}};
    out.push_back(it);
  }
  for (const auto& m : d.lidar) {
    StreamItem it{StreamItem::kLidar, m.stamp_ns + static_cast<int64_t>(lidar_latency_s * 1e9), {}, m, {}};
    out.push_back(it);
  }
  for (const auto& m : d.radar) {
    StreamItem it{StreamItem::kRadar, m.stamp_ns + static_cast<int64_t>(radar_latency_s * 1e9), {}, {}, m};
    out.push_back(it);
  }
  std::stable_sort(out.begin(), out.end(), [](const StreamItem& a, const StreamItem& b) {
    if (a.arrival_ns != b.arrival_ns) return a.arrival_ns < b.arrival_ns;
    return a.kind == StreamItem::kImu && b.kind != StreamItem::kImu;
  });
  return out;
}

VehicleParams TestVehicle() {
  VehicleParams v;
  v.T_imu_radar.R = FromRollPitchYaw(0.0, 2.0 * M_PI / 180.0, 0.0);
  v.T_imu_radar.p = Vec3(1.20, 0.05, 0.35);
  v.T_imu_lidar.R = FromRollPitchYaw(0.0, 0.0, M_PI / 2.0);
  v.T_imu_lidar.p = Vec3(0.40, 0.0, 0.90);
  return v;
}

}  // namespace roamer::smoother_test
