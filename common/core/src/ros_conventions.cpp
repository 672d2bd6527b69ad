#include "roamer/core/ros_conventions.h"

#include <limits>

namespace roamer {

Mat6 PoseCovarianceToRos(const Mat6& cov_rot_pos, const Mat3& R_world_imu) {
  Mat6 J = Mat6::Zero();
  J.block<3, 3>(0, 3).setIdentity();    // δp_world ← δp
  J.block<3, 3>(3, 0) = R_world_imu;    // δθ_world ← R δθ_body
  const Mat6 ros = J * cov_rot_pos * J.transpose();
  return 0.5 * (ros + ros.transpose());
}

Mat6 TwistCovarianceToRos(const Mat3& vel_cov_world, const Mat3& rot_cov_body,
                          const Vec3& v_body_mps, const Mat3& R_world_imu,
                          double omega_variance_radps2) {
  const Mat3 S = Skew(v_body_mps);
  Mat3 lin = R_world_imu.transpose() * vel_cov_world * R_world_imu + S * rot_cov_body * S.transpose();
  lin = 0.5 * (lin + lin.transpose());
  Mat6 ros = Mat6::Zero();
  ros.block<3, 3>(0, 0) = lin;
  ros.block<3, 3>(3, 3) = omega_variance_radps2 * Mat3::Identity();
  return ros;
}

bool NsToRosTime(int64_t t_ns, int32_t* sec, uint32_t* nanosec) {
  int64_t s = t_ns / 1'000'000'000LL;
  int64_t ns = t_ns % 1'000'000'000LL;
  if (ns < 0) {
    ns += 1'000'000'000LL;
    --s;
  }
  if (s < std::numeric_limits<int32_t>::min() || s > std::numeric_limits<int32_t>::max())
    return false;
  *sec = static_cast<int32_t>(s);
  *nanosec = static_cast<uint32_t>(ns);
  return true;
}

int64_t RosTimeToNs(int32_t sec, uint32_t nanosec) {
  return static_cast<int64_t>(sec) * 1'000'000'000LL + static_cast<int64_t>(nanosec);
}

}  // namespace roamer
