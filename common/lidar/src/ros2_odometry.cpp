#include "roamer/lidar/ros2_odometry.h"

#include <algorithm>
#include <cmath>

#include "roamer/core/ros_conventions.h"

namespace roamer::lidar {

const char* ToString(Ros2OdometryReject r) {
  switch (r) {
    case Ros2OdometryReject::kNone:
      return "none";
    case Ros2OdometryReject::kBadStamp:
      return "bad_stamp";
    case Ros2OdometryReject::kChildFrameMismatch:
      return "child_frame_mismatch";
    case Ros2OdometryReject::kFrameMismatch:
      return "frame_mismatch";
    case Ros2OdometryReject::kBadCovariance:
      return "bad_covariance";
    case Ros2OdometryReject::kCount:
      break;
  }
  return "unknown";
}

Mat6 Ros2OdometryConverter::CovarianceToBody(const std::array<double, 36>& ros_cov,
                                             const Mat3& R_odom_body) {
  Mat6 ros;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) ros(r, c) = ros_cov[6 * r + c];
  // P: [rot; trans] = P · [trans; rot].
  Mat6 P = Mat6::Zero();
  P.block<3, 3>(0, 3).setIdentity();
  P.block<3, 3>(3, 0).setIdentity();
  Mat6 B = Mat6::Zero();
  B.block<3, 3>(0, 0) = R_odom_body.transpose();
  B.block<3, 3>(3, 3) = R_odom_body.transpose();
  const Mat6 T = B * P;
  Mat6 body = T * ros * T.transpose();
  return 0.5 * (body + body.transpose());
}

Ros2OdometryReject Ros2OdometryConverter::Convert(const Ros2OdometryInput& in,
                                                  LidarPoseSample* out) {
  ++counters_.messages;
  auto reject = [&](Ros2OdometryReject r) {
    ++counters_.rejected[static_cast<size_t>(r)];
    return r;
  };
  if (in.stamp_nanosec >= 1'000'000'000u || in.stamp_sec < 0)
    return reject(Ros2OdometryReject::kBadStamp);
  if (!params_.frame_id.empty() && in.frame_id != params_.frame_id)
    return reject(Ros2OdometryReject::kFrameMismatch);
  const std::string& want_child =
      params_.child_frame_id.empty() ? child_frame_id_ : params_.child_frame_id;
  if (!want_child.empty() && in.child_frame_id != want_child)
    return reject(Ros2OdometryReject::kChildFrameMismatch);

  bool all_zero = true;
  for (double v : in.pose_covariance) all_zero = all_zero && v == 0.0;
  LidarPoseSample s;
  s.stamp_ns = RosTimeToNs(in.stamp_sec, in.stamp_nanosec);
  s.has_seq = false;
  s.p_odom_lidar_m = in.position;
  const auto& q = in.orientation_xyzw;
  s.q_odom_lidar = Quat(q[3], q[0], q[1], q[2]);
  if (!all_zero) {
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        const double v = in.pose_covariance[6 * r + c];
        const double vt = in.pose_covariance[6 * c + r];
        if (!std::isfinite(v) ||
            std::abs(v - vt) > 1e-9 * std::max({1.0, std::abs(v), std::abs(vt)}))
          return reject(Ros2OdometryReject::kBadCovariance);
      }
      if (in.pose_covariance[7 * r] < 0.0) return reject(Ros2OdometryReject::kBadCovariance);
    }
    // The rotation for the frame change needs a usable quaternion; a bad one is left for the
    // chain to reject (non_finite / non_unit_quaternion), with the covariance ignored.
    const double n = s.q_odom_lidar.norm();
    if (std::isfinite(n) && n > 0.5) {
      s.covariance_lidar =
          CovarianceToBody(in.pose_covariance, s.q_odom_lidar.normalized().toRotationMatrix());
      s.has_covariance = true;
    }
  } else {
    ++counters_.without_covariance;
  }
  if (!frame_id_.empty() && in.frame_id != frame_id_) {
    s.reset_flag = true;
    ++counters_.frame_changes;
  }
  frame_id_ = in.frame_id;
  if (child_frame_id_.empty()) child_frame_id_ = in.child_frame_id;
  *out = s;
  return Ros2OdometryReject::kNone;
}

}  // namespace roamer::lidar
