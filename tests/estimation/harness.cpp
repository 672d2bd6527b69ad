#include "harness.h"

#include <algorithm>

namespace roamer::smoother_test {

using estimation::EstimatorState;

RunResult RunStream(estimation::FixedLagSmoother& s, const std::vector<StreamItem>& stream,
              const RunOptions& opt) {
  RunResult r;
  s.SetStateCallback([&r](const EstimatorState& st) { r.states.push_back(st); });
  s.SetSmoothedCallback([&r](const estimation::SmoothedOutput& o) { r.smoothed.push_back(o); });
  bool in_dropout = false;
  for (const StreamItem& it : stream) {
    const int64_t sample_ns = it.kind == StreamItem::kImu     ? it.imu.stamp_ns
                              : it.kind == StreamItem::kLidar ? it.lidar.stamp_ns
                                                              : it.radar.stamp_ns;
    const double t = TimeOf(sample_ns);
    if (t < opt.start_s) continue;
    if (t > opt.stop_s) break;
    if (opt.hook && !opt.hook(it)) continue;
    // Dropout as the paper's: LiDAR factors not added between from and to; the smoother is told
    // (as the supervisor would), based on the arrival time.
    const double t_arr = TimeOf(it.arrival_ns);
    const bool dropout = opt.lidar_dropout_from_s >= 0.0 && t_arr >= opt.lidar_dropout_from_s &&
                         t_arr <= opt.lidar_dropout_to_s;
    if (dropout != in_dropout) {
      s.SetLidarAvailable(!dropout);
      in_dropout = dropout;
    }
    switch (it.kind) {
      case StreamItem::kImu: s.AddImu(it.imu); break;
      case StreamItem::kLidar:
        if (!dropout) s.AddLidar(it.lidar);
        break;
      case StreamItem::kRadar: s.AddRadar(it.radar); break;
    }
  }
  s.SetStateCallback(nullptr);
  s.SetSmoothedCallback(nullptr);
  return r;
}

Alignment AlignAt(const EstimatorState& first, const TruthSample& truth) {
  const double yaw_t = RollPitchYaw(truth.T_world_imu.R).z();
  const double yaw_e = RollPitchYaw(first.T_world_imu.R).z();
  Alignment a;
  a.R = FromRollPitchYaw(0.0, 0.0, yaw_t - yaw_e);
  a.p = truth.T_world_imu.p - a.R * first.T_world_imu.p;
  return a;
}

const TruthSample& TruthAt(const SyntheticData& d, int64_t stamp_ns) {
  const double dt = d.truth.size() > 1 ? d.truth[1].t_s - d.truth[0].t_s : 0.0025;
  const double t = TimeOf(stamp_ns);
  long k = std::lround(t / dt);
  k = std::clamp<long>(k, 0, static_cast<long>(d.truth.size()) - 1);
  return d.truth[static_cast<size_t>(k)];
}

ErrorStats Score(const std::vector<EstimatorState>& states, const SyntheticData& d,
                 const Alignment& align, double from_s, double to_s) {
  ErrorStats e;
  double sw = 0, sb = 0, sf = 0, sl = 0, sv = 0;
  for (const auto& s : states) {
    const double t = TimeOf(s.stamp_ns);
    if (t < from_s || t > to_s) continue;
    const TruthSample& tr = TruthAt(d, s.stamp_ns);
    const Vec3 v_est_world = align.ApplyVec(s.v_world_mps);
    const Mat3 R_est = align.R * s.T_world_imu.R;
    const Vec3 dv = v_est_world - tr.v_world;
    // Body-frame velocity errors (estimated body velocity vs true body velocity): what a
    // forward/lateral speed error means, independent of the unobservable yaw drift.
    const Vec3 dvb = s.T_world_imu.R.transpose() * s.v_world_mps - tr.T_world_imu.R.transpose() * tr.v_world;
    sw += dv.squaredNorm();
    sb += dvb.squaredNorm();
    sf += dvb.x() * dvb.x();
    sl += dvb.y() * dvb.y();
    sv += dvb.z() * dvb.z();
    e.v_lat_max = std::max(e.v_lat_max, std::abs(dvb.y()));
    e.v_world_max = std::max(e.v_world_max, dv.norm());
    e.v_body_max = std::max(e.v_body_max, dvb.norm());
    const double dp = (align.ApplyPoint(s.T_world_imu.p) - tr.T_world_imu.p).norm();
    e.pos_max = std::max(e.pos_max, dp);
    e.pos_final = dp;
    e.rot_max_deg = std::max(e.rot_max_deg,
                             LogSO3(tr.T_world_imu.R.transpose() * R_est).norm() * 180.0 / M_PI);
    ++e.samples;
  }
  if (e.samples > 0) {
    e.v_world_rmse = std::sqrt(sw / e.samples);
    e.v_body_rmse = std::sqrt(sb / e.samples);
    e.v_fwd_rmse = std::sqrt(sf / e.samples);
    e.v_lat_rmse = std::sqrt(sl / e.samples);
    e.v_vert_rmse = std::sqrt(sv / e.samples);
  }
  return e;
}

estimation::SmootherParams SyntheticDriveParams(estimation::FusionMode mode) {
  estimation::SmootherParams p;
  p.mode = mode;
  p.radar_sigma_mps = 0.05;
  p.accel_noise_scale = 1.0;
  p.gyro_noise_scale = 1.0;
  p.imu_bias_walk_scale = 1.0;
  return p;
}

}  // namespace roamer::smoother_test
