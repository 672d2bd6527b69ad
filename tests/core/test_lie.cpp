#include <gtest/gtest.h>

#include <random>

#include "roamer/core/lie.h"

using namespace roamer;

TEST(Lie, ExpLogRoundTrip) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    Vec3 phi(u(rng), u(rng), u(rng));
    if (phi.norm() > 3.1) phi *= 3.1 / phi.norm();
    EXPECT_LT((LogSO3(ExpSO3(phi)) - phi).norm(), 1e-9);
  }
  EXPECT_LT(LogSO3(ExpSO3(Vec3(1e-12, 0, 0))).norm(), 1e-11);
}

TEST(Lie, RightJacobianMatchesFiniteDifference) {
  const Vec3 phi(0.3, -0.7, 0.5);
  const Mat3 Jr = RightJacobianSO3(phi);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Vec3 d = Vec3::Zero();
    d[k] = h;
    // Exp(phi + d) ≈ Exp(phi) Exp(Jr d)
    const Vec3 lhs = LogSO3(ExpSO3(phi).transpose() * ExpSO3(phi + d)) / h;
    EXPECT_LT((lhs - Jr.col(k)).norm(), 1e-5);
  }
  EXPECT_LT((RightJacobianInverseSO3(phi) * Jr - Mat3::Identity()).norm(), 1e-9);
}

TEST(Lie, Se3ExpLogAndAdjoint) {
  Vec6 xi;
  xi << 0.2, -0.1, 0.4, 1.0, -2.0, 0.5;
  const Pose3 T = ExpSE3(xi);
  EXPECT_LT((LogSE3(T) - xi).norm(), 1e-9);
  Vec6 eta;
  eta << 0.01, 0.02, -0.03, 0.1, 0.0, -0.2;
  const Pose3 A = T * ExpSE3(eta) * T.Inverse();
  EXPECT_LT((LogSE3(A) - AdjointSE3(T) * eta).norm(), 1e-9);
}

TEST(Lie, RollPitchYawRoundTrip) {
  const Mat3 R = FromRollPitchYaw(0.1, -0.2, 2.5);
  const Vec3 rpy = RollPitchYaw(R);
  EXPECT_NEAR(rpy.x(), 0.1, 1e-12);
  EXPECT_NEAR(rpy.y(), -0.2, 1e-12);
  EXPECT_NEAR(rpy.z(), 2.5, 1e-12);
}
