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

const char* ToString(CovarianceMode m) {
  switch (m) {
    case CovarianceMode::kConstant:
      return "constant";
    case CovarianceMode::kScaledByDt:
      return "scaled_by_dt";
    case CovarianceMode::kFromSource:
      return "from_source";
  }
  return "unknown";
}

namespace {
using Vec4 = Eigen::Vector4d;
Pose3 PoseOf(const LidarPoseSample& s) { return Pose3::FromQuat(s.q_odom_lidar, s.p_odom_lidar_m); }
bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

Status LidarChainParams::Validate() const {
  const Mat3 RtR = T_imu_lidar.R.transpose() * T_imu_lidar.R;
  if (!T_imu_lidar.R.allFinite() || !T_imu_lidar.p.allFinite() ||
      (RtR - Mat3::Identity()).norm() > 1e-6 || T_imu_lidar.R.determinant() < 0.0)
    return Status::Error("T_imu_lidar: not a rigid transform");
  if (!Positive(rot_sigma_rad)) return Status::Error("rot_sigma_rad: must be > 0");
  if (!Positive(trans_sigma_m)) return Status::Error("trans_sigma_m: must be > 0");
  if (!Positive(nominal_period_s)) return Status::Error("nominal_period_s: must be > 0");
  if (!Positive(quat_unit_tol) || quat_unit_tol > 0.1)
    return Status::Error("quat_unit_tol: must be in (0, 0.1]");
  if (!std::isfinite(out_of_order_tol_s) || out_of_order_tol_s < 0.0)
    return Status::Error("out_of_order_tol_s: must be >= 0");
  if (!Positive(max_gap_s)) return Status::Error("max_gap_s: must be > 0");
  if (!Positive(max_speed_mps)) return Status::Error("max_speed_mps: must be > 0");
  if (!Positive(max_rate_radps)) return Status::Error("max_rate_radps: must be > 0");
  if (!std::isfinite(jump_margin_m) || jump_margin_m < 0.0)
    return Status::Error("jump_margin_m: must be >= 0");
  if (!std::isfinite(jump_margin_rad) || jump_margin_rad < 0.0)
    return Status::Error("jump_margin_rad: must be >= 0");
  if (!std::isfinite(min_quality) || min_quality < 0.0f || min_quality > 1.0f)
    return Status::Error("min_quality: must be in [0, 1]");
  if (withhold_enabled) {
    if (!std::isfinite(withhold_start_s) || withhold_start_s < 0.0)
      return Status::Error("withhold.start_s: must be >= 0");
    if (!std::isfinite(withhold_end_s) || withhold_end_s <= withhold_start_s)
      return Status::Error("withhold.end_s: must be > withhold.start_s");
  }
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
