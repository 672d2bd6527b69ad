// IMU and CAN receive model: noise levels, bias, vibration, sensor clock, receive stamps.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "roamer/sim/imu_model.h"
#include "sim_test_util.h"

namespace roamer::sim {
namespace {

struct Fixture {
  Drive drive = test::BuildDrive("default");
  VehicleParams veh = test::LoadVehicle();
  ScenarioParams sc = test::LoadScenario("default");
  std::vector<ImuModelSample> Run(ImuErrorSwitches sw, uint64_t seed = 1) const {
    return ImuModel(drive, veh.imu, sc.imu, seed, sw).Generate();
  }
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

TEST(ImuModel, SampleClockFollowsTheSensorOscillator) {
  const auto s = F().Run({false, false, false});
  ASSERT_GT(s.size(), 40000u);
  const double drift = F().sc.imu.clock_drift_ppm * 1e-6;
  const double period = 0.0025 / (1.0 + drift);
  for (size_t k = 1; k < s.size(); ++k) {
    ASSERT_NEAR(s[k].t_s - s[k - 1].t_s, period, 1e-9);
    ASSERT_EQ(s[k].sample_time_ticks - s[k - 1].sample_time_ticks, 25u);
    ASSERT_EQ(static_cast<uint16_t>(s[k].group_counter - s[k - 1].group_counter), 1u);
  }
  // SampleTime reads clock_offset_s at drive start: first sample within one period of it.
  const double first_clock_s = s[0].sample_time_ticks * 1e-4;
  EXPECT_GE(first_clock_s, F().sc.imu.clock_offset_s);
  EXPECT_LT(first_clock_s, F().sc.imu.clock_offset_s + 0.0025 + 1e-9);
  EXPECT_GE(s[0].t_s, 0.0);
  EXPECT_LE(s.back().t_s, F().drive.duration_s());
  // Drift accumulates: after ~110 s the sensor clock is off by drift × t from the host.
  const double elapsed_sensor = (s.back().sample_time_ticks - s[0].sample_time_ticks) * 1e-4;
  EXPECT_NEAR(elapsed_sensor - (s.back().t_s - s[0].t_s), drift * (s.back().t_s - s[0].t_s), 1e-6);
}

TEST(ImuModel, WhiteNoiseHasTheDatasheetDensity) {
  const auto s = F().Run({true, false, false});
  const ImuNoiseSpec& spec = F().veh.imu;
  double sa = 0, sg = 0, ma = 0;
  for (const auto& x : s) {
    const Vec3 ea = x.accel_mps2 - x.accel_true_mps2, eg = x.gyro_radps - x.gyro_true_radps;
    sa += ea.squaredNorm();
    sg += eg.squaredNorm();
    ma += ea.sum();
  }
  const double n = 3.0 * s.size();
  EXPECT_NEAR(std::sqrt(sa / n), spec.accel_noise_density * std::sqrt(400.0), 0.02 * spec.accel_noise_density * 20);
  EXPECT_NEAR(std::sqrt(sg / n), spec.gyro_noise_density * std::sqrt(400.0), 0.02 * spec.gyro_noise_density * 20);
  EXPECT_LT(std::abs(ma / n), 5e-4);
}

TEST(ImuModel, BiasIsTurnOnOffsetPlusRandomWalk) {
  const auto s = F().Run({false, true, false});
  const ImuNoiseSpec& spec = F().veh.imu;
  // No other error source: measurement − truth is the bias exactly.
  for (size_t k = 0; k < s.size(); k += 997) {
    EXPECT_LT((s[k].accel_mps2 - s[k].accel_true_mps2 - s[k].accel_bias_mps2).norm(), 1e-12);
    EXPECT_LT((s[k].gyro_radps - s[k].gyro_true_radps - s[k].gyro_bias_radps).norm(), 1e-12);
  }
  EXPECT_LT(s[0].gyro_bias_radps.cwiseAbs().maxCoeff(), 5.0 * spec.gyro_bias_stability);
  EXPECT_LT(s[0].accel_bias_mps2.cwiseAbs().maxCoeff(), 5.0 * spec.accel_bias_stability);
  EXPECT_GT(s[0].gyro_bias_radps.norm(), 0.0);
  // Random walk over the drive: σ = rw·√T per axis; the change must be present and of that order.
  const double T = s.back().t_s - s[0].t_s;
  const double dg = (s.back().gyro_bias_radps - s[0].gyro_bias_radps).norm();
  EXPECT_GT(dg, 0.0);
  EXPECT_LT(dg, 6.0 * spec.gyro_random_walk * std::sqrt(T));
  // Different seeds, different biases.
  const auto s2 = F().Run({false, true, false}, 2);
  EXPECT_NE(s[0].gyro_bias_radps, s2[0].gyro_bias_radps);
}

TEST(ImuModel, VibrationDominatesTheDatasheetNoiseWhenDriving) {
  const auto s = F().Run({false, false, true});
  double rest2 = 0, drive2 = 0, gyro_drive2 = 0;
  size_t nr = 0, nd = 0;
  for (const auto& x : s) {
    const Vec3 e = x.accel_mps2 - x.accel_true_mps2;
    const double v = F().drive.SpeedAt(x.t_s);
    if (v < 0.05) {
      rest2 += e.squaredNorm();
      ++nr;
    } else if (v > 6.0) {
      drive2 += e.squaredNorm();
      gyro_drive2 += (x.gyro_radps - x.gyro_true_radps).squaredNorm();
      ++nd;
    }
  }
  ASSERT_GT(nr, 100u);
  ASSERT_GT(nd, 1000u);
  const double rest_rms = std::sqrt(rest2 / nr), drive_rms = std::sqrt(drive2 / nd);
  const double datasheet = F().veh.imu.accel_noise_density * std::sqrt(400.0) * std::sqrt(3.0);
  std::printf("vibration rms: rest %.3f m/s^2, driving %.3f m/s^2 (%.2f rad/s gyro); datasheet white %.4f m/s^2\n",
              rest_rms, drive_rms, std::sqrt(gyro_drive2 / nd), datasheet);
  EXPECT_GT(drive_rms, 20.0 * datasheet);     // off-road: far above the datasheet
  EXPECT_GT(drive_rms, 3.0 * rest_rms);       // grows with speed and terrain
  EXPECT_GT(rest_rms, datasheet);             // the engine idles at standstill
  EXPECT_LT(rest_rms, 0.2);
}

TEST(CanReceiveModel, StampsAreMonotonicAfterTheBusAndJittered) {
  const ImuSimParams p = F().sc.imu;
  CanReceiveModel m(p, 1);
  const std::vector<int> lens = {4, 2, 4, 6, 6};
  double sum_delay = 0.0, max_delay = 0.0;
  int64_t last = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const int64_t t = 1'700'000'000'000'000'000LL + k * 2'500'000LL + 123;
    const auto st = m.Stamp(t, lens, false);
    ASSERT_EQ(st.size(), lens.size());
    double min_bus = p.sensor_latency_s;
    for (size_t i = 0; i < st.size(); ++i) {
      min_bus += CanReceiveModel::FrameBits(lens[i], false) / p.bus_bitrate_bps;
      ASSERT_GT(st[i], last);
      ASSERT_EQ(st[i] % 1000, 0);
      ASSERT_GE(st[i] - t, static_cast<int64_t>(min_bus * 1e9) - 1000);
      last = st[i];
    }
    const double d = (st.back() - t) * 1e-9;
    sum_delay += d;
    max_delay = std::max(max_delay, d);
  }
  const double bus_s = p.sensor_latency_s + (4 + 2 + 4 + 6 + 6) * 8e-6 + 5 * 50e-6;
  EXPECT_NEAR(sum_delay / n, bus_s + 1.2 * p.rx_jitter_mean_s, 0.25e-3);
  EXPECT_GT(max_delay, bus_s + 1e-3);  // rare multi-ms spikes occur
  EXPECT_GT(CanReceiveModel::FrameBits(6, false) / 1e6, 0.09e-3);
  EXPECT_LT(CanReceiveModel::FrameBits(8, false) / 1e6, 0.14e-3);
}

}  // namespace
}  // namespace roamer::sim
