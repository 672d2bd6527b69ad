#include "roamer/core/lie.h"

#include <algorithm>
#include <cmath>

namespace roamer {

namespace {
constexpr double kSmallAngle = 1e-8;
}

Mat3 Skew(const Vec3& x) {
  Mat3 S;
  S << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return S;
}

Mat3 ExpSO3(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const Mat3 W = Skew(phi);
  if (theta2 < kSmallAngle * kSmallAngle) {
    return Mat3::Identity() + W + 0.5 * W * W;
  }
  const double theta = std::sqrt(theta2);
  return Mat3::Identity() + (std::sin(theta) / theta) * W +
         ((1.0 - std::cos(theta)) / theta2) * W * W;
}

Vec3 LogSO3(const Mat3& R) {
  // Through the quaternion: robust near 0 and π (Eigen picks the numerically stable branch).
  Quat q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < kSmallAngle) {
    return 2.0 * v / q.w();  // first order; q.w() ≈ 1
  }
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

Mat3 RightJacobianSO3(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const Mat3 W = Skew(phi);
  if (theta2 < 1e-10) {
    return Mat3::Identity() - 0.5 * W + (1.0 / 6.0) * W * W;
  }
  const double theta = std::sqrt(theta2);
  return Mat3::Identity() - ((1.0 - std::cos(theta)) / theta2) * W +
         ((theta - std::sin(theta)) / (theta2 * theta)) * W * W;
}

Mat3 RightJacobianInverseSO3(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const Mat3 W = Skew(phi);
  if (theta2 < 1e-10) {
    return Mat3::Identity() + 0.5 * W + (1.0 / 12.0) * W * W;
  }
  const double theta = std::sqrt(theta2);
  return Mat3::Identity() + 0.5 * W +
         (1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta))) * W * W;
}

Mat3 LeftJacobianSO3(const Vec3& phi) { return RightJacobianSO3(-phi); }
Mat3 LeftJacobianInverseSO3(const Vec3& phi) { return RightJacobianInverseSO3(-phi); }

Mat3 NormalizeRotation(const Mat3& R) { return Quat(R).normalized().toRotationMatrix(); }

Vec6 LogSE3(const Pose3& T) {
  Vec6 xi;
  const Vec3 phi = LogSO3(T.R);
  xi.head<3>() = phi;
  xi.tail<3>() = LeftJacobianInverseSO3(phi) * T.p;
  return xi;
}

Pose3 ExpSE3(const Vec6& xi) {
  const Vec3 phi = xi.head<3>();
  return {ExpSO3(phi), LeftJacobianSO3(phi) * xi.tail<3>()};
}

Mat6 AdjointSE3(const Pose3& T) {
  Mat6 A = Mat6::Zero();
  A.block<3, 3>(0, 0) = T.R;
  A.block<3, 3>(3, 0) = Skew(T.p) * T.R;
  A.block<3, 3>(3, 3) = T.R;
  return A;
}

Vec3 RollPitchYaw(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Mat3 FromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

}  // namespace roamer
