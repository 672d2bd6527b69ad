#pragma once
// SO(3)/SE(3) helpers on Eigen, one convention for the whole project.
//
// Rotations are Eigen::Matrix3d or Eigen::Quaterniond. Tangent vectors are "right" (body-frame)
// perturbations: R ⊞ δ = R · Exp(δ), as in Forster et al. (2017) and Solà et al. (2021).
// Poses are Pose3 {R, p} meaning T_a_b: a point in b maps to a as x_a = R x_b + p.
// The SE(3) tangent vector used by the LiDAR factor is ordered [rotation; translation] with
// Log(T) = [Log(R); J_l(Log R)^-1 p] (the exact SE(3) logarithm, Solà eq. 173).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace roamer {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

/// x^ : the skew-symmetric matrix with x^ y = x × y.
Mat3 Skew(const Vec3& x);
/// Exp: so(3) → SO(3) (Rodrigues), exact near zero.
Mat3 ExpSO3(const Vec3& phi);
/// Log: SO(3) → so(3), angle in [0, π].
Vec3 LogSO3(const Mat3& R);
/// Right Jacobian of SO(3): Exp(φ + δ) ≈ Exp(φ) Exp(Jr(φ) δ).
Mat3 RightJacobianSO3(const Vec3& phi);
/// Inverse right Jacobian of SO(3).
Mat3 RightJacobianInverseSO3(const Vec3& phi);
/// Left Jacobian of SO(3) (= Jr(−φ)) and its inverse.
Mat3 LeftJacobianSO3(const Vec3& phi);
Mat3 LeftJacobianInverseSO3(const Vec3& phi);
/// Re-orthonormalises a rotation matrix (polar decomposition via quaternion).
Mat3 NormalizeRotation(const Mat3& R);

/// A rigid transform T_a_b.
struct Pose3 {
  Mat3 R = Mat3::Identity();  ///< rotation b → a
  Vec3 p = Vec3::Zero();      ///< position of b's origin in a [m]

  static Pose3 Identity() { return {}; }
  Pose3 operator*(const Pose3& o) const { return {R * o.R, R * o.p + p}; }
  Vec3 operator*(const Vec3& x) const { return R * x + p; }
  Pose3 Inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  Quat q() const { return Quat(R).normalized(); }
  static Pose3 FromQuat(const Quat& q, const Vec3& p) { return {q.normalized().toRotationMatrix(), p}; }
};

/// SE(3) logarithm ordered [rotation; translation].
Vec6 LogSE3(const Pose3& T);
/// SE(3) exponential ordered [rotation; translation].
Pose3 ExpSE3(const Vec6& xi);
/// Adjoint of T (for the [rotation; translation] ordering): Ad_T ξ = Log(T Exp(ξ) T⁻¹).
Mat6 AdjointSE3(const Pose3& T);

/// Roll, pitch, yaw (ZYX, R = Rz(yaw) Ry(pitch) Rx(roll)) [rad].
Vec3 RollPitchYaw(const Mat3& R);
Mat3 FromRollPitchYaw(double roll, double pitch, double yaw);

}  // namespace roamer
