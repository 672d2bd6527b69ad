#include "roamer/lidar/chain.h"

#include <cassert>
#include <cmath>
#include <string>

#include "roamer/core/time.h"

namespace roamer::lidar {

const char* ToString(PoseRejectReason r) {
  switch (r) {
    case PoseRejectReason::kNone:
      return "none";
    case PoseRejectReason::kNonFinite:
      return "non_finite";
    case PoseRejectReason::kNonUnitQuaternion:
      return "non_unit_quaternion";
    case PoseRejectReason::kDuplicate:
      return "duplicate";
    case PoseRejectReason::kOutOfOrder:
      return "out_of_order";
    case PoseRejectReason::kLowQuality:
      return "low_quality";
    case PoseRejectReason::kCount:
      break;
  }
  return "unknown";
}

const char* ToString(ChainStartReason r) {
  switch (r) {
    case ChainStartReason::kFirstPose:
      return "first_pose";
    case ChainStartReason::kOriginJump:
      return "origin_jump";
    case ChainStartReason::kStampBack:
      return "stamp_back";
    case ChainStartReason::kSequenceRestart:
      return "sequence_restart";
    case ChainStartReason::kGap:
      return "gap";
    case ChainStartReason::kUpstreamFlag:
      return "upstream_flag";
    case ChainStartReason::kAfterWithhold:
      return "after_withhold";
    case ChainStartReason::kCount:
      break;
  }
  return "unknown";
}

const char* ToString(CovarianceMode m) { return EnumName(m); }

namespace {
using Vec4 = Eigen::Vector4d;
Pose3 PoseOf(const LidarPoseSample& s) { return Pose3::FromQuat(s.q_odom_lidar, s.p_odom_lidar_m); }
}  // namespace

const ParamTable<LidarChainParams>& LidarChainParamTable() {
  using P = LidarChainParams;
  constexpr double kTwoPi = 6.283185307179586;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, covariance_mode, "covariance.mode", "", Range::Any(), "constant, scaled by dt / nominal_period_s, or the source's own"),
      ROAMER_PARAM_REQUIRED(P, rot_sigma_rad, "covariance.rot_sigma_rad", "rad", Range::OpenClosed(0, 1), "per-axis std of the increment's rotation (LiDAR frame, one nominal period)"),
      ROAMER_PARAM_REQUIRED(P, trans_sigma_m, "covariance.trans_sigma_m", "m", Range::OpenClosed(0, 10), "per-axis std of the increment's translation (LiDAR frame, one nominal period)"),
      ROAMER_PARAM(P, nominal_period_s, "covariance.nominal_period_s", "s", Range::OpenClosed(0, 10), "scan period the sigmas refer to (default: 1 / vehicle lidar_rate_hz)"),
      ROAMER_PARAM(P, quat_unit_tol, "chain.quat_unit_tol", "", Range::OpenClosed(0, 0.1), "accepted |norm(q) - 1|; the pose is re-normalised"),
      ROAMER_PARAM(P, out_of_order_tol_s, "chain.out_of_order_tol_s", "s", Range::Closed(0, 3600), "a stamp back by at most this is a late pose (rejected); more: a reset (new chain)"),
      ROAMER_PARAM(P, max_gap_s, "chain.max_gap_s", "s", Range::OpenClosed(0, 3600), "a longer gap between poses starts a new chain"),
      ROAMER_PARAM(P, max_speed_mps, "chain.max_speed_mps", "m/s", Range::OpenClosed(0, 500), "origin jump: translation > max_speed * dt + margin"),
      ROAMER_PARAM(P, max_rate_radps, "chain.max_rate_radps", "rad/s", Range::OpenClosed(0, 100), "origin jump: rotation > max_rate * dt + margin"),
      ROAMER_PARAM(P, jump_margin_m, "chain.jump_margin_m", "m", Range::Closed(0, 1000), "slack added to the translation bound"),
      ROAMER_PARAM(P, jump_margin_rad, "chain.jump_margin_rad", "rad", Range::Closed(0, kTwoPi), "slack added to the rotation bound"),
      ROAMER_PARAM(P, min_quality, "chain.min_quality", "", Range::Closed(0, 1), "poses with a lower quality are rejected"),
      ROAMER_PARAM(P, withhold_enabled, "withhold.enabled", "", Range::Any(), "dropout emulation: no factors in [start_s, end_s]"),
      ROAMER_PARAM(P, withhold_start_s, "withhold.start_s", "s", Range::Closed(0, 1e6), "window start after the first pose's stamp"),
      ROAMER_PARAM(P, withhold_end_s, "withhold.end_s", "s", Range::Closed(0, 1e6), "window end after the first pose's stamp (> start_s)"),
  };
  return t;
}

Status LidarChainParams::Validate() const {
  const Mat3 RtR = T_imu_lidar.R.transpose() * T_imu_lidar.R;
  if (!T_imu_lidar.R.allFinite() || !T_imu_lidar.p.allFinite() ||
      (RtR - Mat3::Identity()).norm() > 1e-6 || T_imu_lidar.R.determinant() < 0.0)
    return Status::Error("T_imu_lidar: not a rigid transform");
  if (Status s = CheckRanges(LidarChainParamTable(), *this); !s) return s;
  if (withhold_enabled && !(withhold_end_s > withhold_start_s))
    return Status::Error("withhold.end_s: must be > withhold.start_s");
  return Status::Ok();
}

uint64_t ChainCounters::rejected_total() const {
  uint64_t n = 0;
  for (uint64_t v : rejected) n += v;
  return n;
}

uint64_t ChainCounters::resets() const {
  using R = ChainStartReason;
  uint64_t n = 0;
  for (R r : {R::kOriginJump, R::kStampBack, R::kSequenceRestart, R::kGap, R::kUpstreamFlag})
    n += chain_starts[static_cast<size_t>(r)];
  return n;
}

LidarOdometryChain::LidarOdometryChain(const LidarChainParams& params) : params_(params) {
  assert(params_.Validate().ok);
  chain_id_ = params_.first_chain_id;
}

Pose3 LidarOdometryChain::ToImuFrame(const Pose3& T_imu_lidar, const Pose3& T_lidar_prev_curr) {
  Pose3 T = T_imu_lidar * T_lidar_prev_curr * T_imu_lidar.Inverse();
  T.R = NormalizeRotation(T.R);
  return T;
}

Mat6 LidarOdometryChain::CovarianceToImuFrame(const Pose3& T_imu_lidar, const Mat6& cov_lidar) {
  const Mat6 Ad = AdjointSE3(T_imu_lidar);
  Mat6 cov = Ad * cov_lidar * Ad.transpose();
  return 0.5 * (cov + cov.transpose());  // keep it exactly symmetric for the Cholesky downstream
}

void LidarOdometryChain::BreakChain(ChainStartReason reason) {
  if (has_prev_) pending_reason_ = reason;
  has_prev_ = false;
}

void LidarOdometryChain::StartChain(const LidarPoseSample& s, ChainStartReason reason,
                                    ChainStep* step) {
  if (!ever_started_) {
    ever_started_ = true;
    window_start_ns_ = s.stamp_ns + SecondsToNs(params_.withhold_start_s);
    window_end_ns_ = s.stamp_ns + SecondsToNs(params_.withhold_end_s);
  } else {
    ++chain_id_;
  }
  ++counters_.chain_starts[static_cast<size_t>(reason)];
  step->chain_started = reason;
  prev_ = s;
  has_prev_ = true;
  pending_reason_.reset();
}

Mat6 LidarOdometryChain::CovarianceFor(const LidarPoseSample& s, double dt_s) {
  Mat6 cov_lidar = Mat6::Zero();
  const double vr = params_.rot_sigma_rad * params_.rot_sigma_rad;
  const double vt = params_.trans_sigma_m * params_.trans_sigma_m;
  cov_lidar.diagonal() << vr, vr, vr, vt, vt, vt;
  switch (params_.covariance_mode) {
    case CovarianceMode::kConstant:
      break;
    case CovarianceMode::kScaledByDt:
      cov_lidar *= dt_s / params_.nominal_period_s;
      break;
    case CovarianceMode::kFromSource:
      if (s.has_covariance) {
        cov_lidar = s.covariance_lidar;
      } else {
        ++counters_.covariance_fallback;
      }
      break;
  }
  return CovarianceToImuFrame(params_.T_imu_lidar, cov_lidar);
}

ChainStep LidarOdometryChain::Push(const LidarPoseSample& in) {
  ChainStep step;
  ++counters_.poses_in;
  auto reject = [&](PoseRejectReason r) {
    ++counters_.rejected[static_cast<size_t>(r)];
    step.rejected = r;
    return step;
  };

  // 1. The sample on its own.
  const Vec4 q_coeffs = in.q_odom_lidar.coeffs();
  if (!q_coeffs.allFinite() || !in.p_odom_lidar_m.allFinite() || !std::isfinite(in.quality) ||
      (in.has_covariance && !in.covariance_lidar.allFinite()))
    return reject(PoseRejectReason::kNonFinite);
  if (std::abs(q_coeffs.norm() - 1.0) > params_.quat_unit_tol)
    return reject(PoseRejectReason::kNonUnitQuaternion);
  if (in.quality < params_.min_quality) return reject(PoseRejectReason::kLowQuality);
  LidarPoseSample s = in;
  s.q_odom_lidar.normalize();

  // 2. Chain starts that need no predecessor.
  if (!has_prev_) {
    StartChain(s,
               ever_started_ ? pending_reason_.value_or(ChainStartReason::kGap)
                             : ChainStartReason::kFirstPose,
               &step);
    return step;
  }
  if (s.reset_flag) {
    StartChain(s, ChainStartReason::kUpstreamFlag, &step);
    return step;
  }

  // 3. Order against the predecessor.
  const int64_t dt_ns = s.stamp_ns - prev_.stamp_ns;
  if (dt_ns == 0) return reject(PoseRejectReason::kDuplicate);
  if (dt_ns < 0) {
    if (-dt_ns <= SecondsToNs(params_.out_of_order_tol_s))
      return reject(PoseRejectReason::kOutOfOrder);
    StartChain(s, ChainStartReason::kStampBack, &step);
    return step;
  }
  if (s.has_seq && prev_.has_seq) {
    // Wrap-safe difference: a 32-bit counter that wrapped still counts as "forward".
    const int32_t dseq = static_cast<int32_t>(s.seq - prev_.seq);
    if (dseq == 0) return reject(PoseRejectReason::kDuplicate);
    if (dseq < 0) {
      StartChain(s, ChainStartReason::kSequenceRestart, &step);
      return step;
    }
    counters_.sequence_gaps += static_cast<uint64_t>(dseq - 1);
  }
  const double dt_s = NsToSeconds(dt_ns);
  if (dt_s > params_.max_gap_s) {
    StartChain(s, ChainStartReason::kGap, &step);
    return step;
  }

  // 4. The increment, and the plausibility of its size for the elapsed time.
  const Pose3 T_lidar_prev_curr = PoseOf(prev_).Inverse() * PoseOf(s);
  const double moved_m = T_lidar_prev_curr.p.norm();
  const double turned_rad = LogSO3(T_lidar_prev_curr.R).norm();
  if (moved_m > params_.max_speed_mps * dt_s + params_.jump_margin_m ||
      turned_rad > params_.max_rate_radps * dt_s + params_.jump_margin_rad) {
    StartChain(s, ChainStartReason::kOriginJump, &step);
    return step;
  }

  // 5. Withholding: no factor overlapping the window, and a fresh chain after it.
  if (params_.withhold_enabled && prev_.stamp_ns < window_end_ns_ &&
      s.stamp_ns > window_start_ns_) {
    ++counters_.withheld;
    step.withheld = true;
    if (s.stamp_ns >= window_end_ns_) {
      StartChain(s, ChainStartReason::kAfterWithhold, &step);
    } else {
      prev_ = s;
    }
    return step;
  }

  LidarOdometryMeasurement m;
  m.stamp_prev_ns = prev_.stamp_ns;
  m.stamp_ns = s.stamp_ns;
  m.seq = out_seq_++;
  m.chain_id = chain_id_;
  m.T_prev_curr = ToImuFrame(params_.T_imu_lidar, T_lidar_prev_curr);
  m.covariance = CovarianceFor(s, dt_s);
  m.quality = s.quality;
  step.factor = m;
  ++counters_.factors;
  prev_ = s;
  return step;
}

}  // namespace roamer::lidar
