#pragma once
// A known IMU trajectory and helpers shared by the estimation tests.
#include <cmath>

#include "roamer/core/lie.h"
#include "roamer/estimation/imu_preintegration.h"

namespace roamer::estimation {

constexpr double kGravity = 9.80665;
inline const Vec3 kGravityWorld(0.0, 0.0, -kGravity);

// A known trajectory: constant body rate, sinusoidal world acceleration.
//   R(t) = R0 Exp(ω t),  a_w(t) = A ⊙ sin(2π f t + φ),  v, p its closed-form integrals.
struct AnalyticTrajectory {
  Mat3 R0 = FromRollPitchYaw(0.1, -0.05, 0.7);
  Vec3 omega_radps{0.3, -0.2, 0.5};
  Vec3 A_mps2{2.0, -1.0, 0.5};
  Vec3 phase{0.3, 1.1, -0.4};
  double f_hz = 0.5;
  Vec3 p0{1.0, 2.0, 3.0};
  Vec3 v0{5.0, 0.5, -0.2};

  double w() const { return 2.0 * M_PI * f_hz; }
  Mat3 R(double t) const { return R0 * ExpSO3(omega_radps * t); }
  Vec3 a_world(double t) const {
    Vec3 a;
    for (int k = 0; k < 3; ++k) a[k] = A_mps2[k] * std::sin(w() * t + phase[k]);
    return a;
  }
  Vec3 v(double t) const {
    Vec3 v = v0;
    for (int k = 0; k < 3; ++k)
      v[k] += A_mps2[k] * (std::cos(phase[k]) - std::cos(w() * t + phase[k])) / w();
    return v;
  }
  Vec3 p(double t) const {
    Vec3 p = p0 + v0 * t;
    for (int k = 0; k < 3; ++k) {
      p[k] += A_mps2[k] / w() *
              (std::cos(phase[k]) * t - (std::sin(w() * t + phase[k]) - std::sin(phase[k])) / w());
    }
    return p;
  }
  Vec3 specific_force(double t) const { return R(t).transpose() * (a_world(t) - kGravityWorld); }
};

inline ImuNoiseParams Noise() { return ImuNoiseParams{}; }

// Preintegrates [t0, t0 + T] at rate_hz with measurements carrying biases (ba, bg).
inline ImuPreintegration Preintegrate(const AnalyticTrajectory& traj, double t0, double T,
                                      double rate_hz, const Vec3& ba_true, const Vec3& bg_true,
                                      const Vec3& ba_lin, const Vec3& bg_lin,
                                      const ImuNoiseParams& noise = Noise()) {
  ImuPreintegration pre(ba_lin, bg_lin, noise);
  const int n = static_cast<int>(std::lround(T * rate_hz));
  const double dt = T / n;
  for (int k = 0; k < n; ++k) {
    const double t = t0 + k * dt;
    pre.Integrate(traj.specific_force(t) + ba_true, traj.omega_radps + bg_true, dt);
  }
  return pre;
}

struct TruthDeltas {
  Mat3 dR;
  Vec3 dv, dp;
};
inline TruthDeltas Truth(const AnalyticTrajectory& traj, double t0, double T) {
  const Mat3 RiT = traj.R(t0).transpose();
  return {RiT * traj.R(t0 + T), RiT * (traj.v(t0 + T) - traj.v(t0) - kGravityWorld * T),
          RiT * (traj.p(t0 + T) - traj.p(t0) - traj.v(t0) * T - 0.5 * kGravityWorld * T * T)};
}

}  // namespace roamer::estimation
