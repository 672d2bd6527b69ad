// Accuracy: the noise-free IMU of a whole drive, integrated from the truth's initial state,
// reproduces the truth trajectory. This is the check that the specific force and body rate the
// IMU model reports are exactly those of the truth poses (gravity (0, 0, −g), no Coriolis).
//
// Integrator: RK4 on (q, v, p) between consecutive 400 Hz samples; the inputs at the step's
// midpoint come from cubic (Catmull-Rom) interpolation of the four neighbouring samples.
#include <gtest/gtest.h>

#include <cmath>

#include "roamer/sim/imu_model.h"
#include "sim_test_util.h"

namespace roamer::sim {
namespace {

struct State {
  Quat q;
  Vec3 v, p;
};

struct Deriv {
  Vec3 omega;  // body rate: q' = ½ q ⊗ (0, ω)
  Vec3 a;      // world acceleration
  Vec3 v;
};

State Step(const State& s, const Deriv& d, double dt) {
  State o;
  const Quat dq(0.0, 0.5 * d.omega.x() * dt, 0.5 * d.omega.y() * dt, 0.5 * d.omega.z() * dt);
  Quat qd = s.q * dq;
  o.q = Quat(s.q.w() + qd.w(), s.q.x() + qd.x(), s.q.y() + qd.y(), s.q.z() + qd.z());
  o.v = s.v + d.a * dt;
  o.p = s.p + d.v * dt;
  return o;
}

struct Result {
  double max_pos_err_m = 0.0;
  double max_rot_err_rad = 0.0;
  double max_vel_err_mps = 0.0;
  double distance_m = 0.0;
};

Result IntegrateDrive(const std::string& scenario) {
  const Drive drive = test::BuildDrive(scenario);
  const VehicleParams veh = test::LoadVehicle();
  const ScenarioParams sc = test::LoadScenario(scenario);
  ImuErrorSwitches off;
  off.white_noise = off.bias = off.vibration = false;
  const std::vector<ImuModelSample> imu = ImuModel(drive, veh.imu, sc.imu, 1, off).Generate();
  const Vec3 g(0, 0, -drive.gravity_mps2());
  const TruthState s0 = drive.truth().At(imu[0].t_s);
  State st{Quat(s0.T_world_imu.R), s0.v_world_mps, s0.T_world_imu.p};
  Result r;
  r.distance_m = drive.Stats().distance_m;
  auto cubic_mid = [&](size_t k, auto get) -> Vec3 {
    const size_t a = k == 0 ? 0 : k - 1, d = std::min(imu.size() - 1, k + 2);
    return (-get(imu[a]) + 9.0 * get(imu[k]) + 9.0 * get(imu[k + 1]) - get(imu[d])) / 16.0;
  };
  auto gyro = [](const ImuModelSample& s) { return s.gyro_radps; };
  auto accel = [](const ImuModelSample& s) { return s.accel_mps2; };
  for (size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = imu[k + 1].t_s - imu[k].t_s;
    const Vec3 w0 = imu[k].gyro_radps, w1 = imu[k + 1].gyro_radps, wm = cubic_mid(k, gyro);
    const Vec3 f0 = imu[k].accel_mps2, f1 = imu[k + 1].accel_mps2, fm = cubic_mid(k, accel);
    auto deriv = [&](const State& s, const Vec3& w, const Vec3& f) {
      return Deriv{w, s.q.normalized().toRotationMatrix() * f + g, s.v};
    };
    const Deriv k1 = deriv(st, w0, f0);
    const State s2 = Step(st, k1, 0.5 * dt);
    const Deriv k2 = deriv(s2, wm, fm);
    const State s3 = Step(st, k2, 0.5 * dt);
    const Deriv k3 = deriv(s3, wm, fm);
    const State s4 = Step(st, k3, dt);
    const Deriv k4 = deriv(s4, w1, f1);
    const Deriv avg{(k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega) / 6.0, (k1.a + 2 * k2.a + 2 * k3.a + k4.a) / 6.0,
                    (k1.v + 2 * k2.v + 2 * k3.v + k4.v) / 6.0};
    // The quaternion stage uses the RK4-averaged rate over the step (exact exponential update).
    st.q = (st.q * Quat(Eigen::AngleAxisd(avg.omega.norm() * dt, avg.omega.norm() > 0 ? avg.omega.normalized() : Vec3::UnitX())))
               .normalized();
    st.v += avg.a * dt;
    st.p += avg.v * dt;
    const TruthState ts = drive.truth().At(imu[k + 1].t_s);
    r.max_pos_err_m = std::max(r.max_pos_err_m, (st.p - ts.T_world_imu.p).norm());
    r.max_vel_err_mps = std::max(r.max_vel_err_mps, (st.v - ts.v_world_mps).norm());
    r.max_rot_err_rad = std::max(r.max_rot_err_rad, LogSO3(ts.T_world_imu.R.transpose() * st.q.toRotationMatrix()).norm());
  }
  return r;
}

TEST(ImuIntegration, NoiseFreeImuReproducesTheDefaultDrive) {
  const Result r = IntegrateDrive("default");
  std::printf("default: %.0f m, max position error %.4f m, velocity %.5f m/s, attitude %.2e rad\n",
              r.distance_m, r.max_pos_err_m, r.max_vel_err_mps, r.max_rot_err_rad);
  // Measured (seed 1): 7.6 mm, 0.36 mm/s, 2.2e-6 rad over 974 m; bounds ~4x that. What remains
  // is the integrator's error on 400 Hz samples of the 10–25 Hz bump response.
  EXPECT_LT(r.max_pos_err_m, 0.03);
  EXPECT_LT(r.max_vel_err_mps, 2e-3);
  EXPECT_LT(r.max_rot_err_rad, 3e-5);
}

TEST(ImuIntegration, NoiseFreeImuReproducesTheTwistyDrive) {
  const Result r = IntegrateDrive("twisty");
  std::printf("twisty: %.0f m, max position error %.4f m, velocity %.5f m/s, attitude %.2e rad\n",
              r.distance_m, r.max_pos_err_m, r.max_vel_err_mps, r.max_rot_err_rad);
  // Measured (seed 1): 6.7 mm, 0.16 mm/s, 6.1e-6 rad over 341 m.
  EXPECT_LT(r.max_pos_err_m, 0.03);
  EXPECT_LT(r.max_vel_err_mps, 2e-3);
  EXPECT_LT(r.max_rot_err_rad, 3e-5);
}

}  // namespace
}  // namespace roamer::sim
