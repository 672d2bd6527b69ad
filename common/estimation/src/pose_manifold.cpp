#include "roamer/estimation/pose_manifold.h"

#include <Eigen/Core>

namespace roamer::estimation {

namespace {
using RowMat76 = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;
using RowMat67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;

// Quaternion exponential, exact and safe at zero angle.
Quat ExpQuat(const Vec3& dtheta) {
  const double angle = dtheta.norm();
  if (angle < 1e-12) {
    return Quat(1.0, 0.5 * dtheta.x(), 0.5 * dtheta.y(), 0.5 * dtheta.z()).normalized();
  }
  return Quat(Eigen::AngleAxisd(angle, dtheta / angle));
}
}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<const Vec3> p(x);
  Eigen::Map<const Quat> q(x + 3);
  Eigen::Map<const Vec3> dtheta(delta + kPoseRot);
  Eigen::Map<const Vec3> dp(delta + kPosePos);
  Eigen::Map<Vec3> p_out(x_plus_delta);
  Eigen::Map<Quat> q_out(x_plus_delta + 3);
  p_out = p + dp;
  q_out = (q.normalized() * ExpQuat(dtheta)).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<RowMat76> J(jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vec6>{y_minus_x} = PoseMinus(y, x);
  return true;
}

bool PoseManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<RowMat67> J(jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

Pose3 PoseFromBlock(const double* x) {
  return Pose3::FromQuat(Quat(Eigen::Map<const Quat>(x + 3)), Vec3(x[0], x[1], x[2]));
}

void PoseToBlock(const Pose3& T_world_imu, double* x) {
  Eigen::Map<Vec3>{x} = T_world_imu.p;
  Eigen::Map<Quat>{x + 3} = T_world_imu.q();
}

Vec6 PoseMinus(const double* y, const double* x) {
  Vec6 d;
  const Quat qx = Eigen::Map<const Quat>(x + 3).normalized();
  const Quat qy = Eigen::Map<const Quat>(y + 3).normalized();
  d.segment<3>(kPoseRot) = LogSO3((qx.conjugate() * qy).toRotationMatrix());
  d.segment<3>(kPosePos) = Eigen::Map<const Vec3>(y) - Eigen::Map<const Vec3>(x);
  return d;
}

}  // namespace roamer::estimation
