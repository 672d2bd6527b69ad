// SensorClockMapper: SampleTime ticks → host clock under receive jitter, crystal drift, counter
// wrap and sensor restart; the tick-unit check refuses configs that contradict the data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "roamer/can/sensor_clock.h"

namespace roamer::can {
namespace {

constexpr double kTick = 1e-4;
constexpr double kPeriod = 1.0 / 400.0;
constexpr int64_t kHost0 = 1'700'000'000'000'000'000LL;
constexpr double kMinLatency = 300e-6;  // fixed part of the receive delay [s]

/// A 400 Hz sensor whose crystal runs fast by drift_ppm, received with latency ≥ kMinLatency:
/// exponential queueing (mean 200 µs) plus 2 % of samples delayed 2-8 ms (bursts, scheduling).
struct SimSensor {
  double drift_ppm = 0.0;
  uint32_t tick0 = 1000;
  std::mt19937 rng{42};
  std::exponential_distribution<double> queue{1.0 / 200e-6};
  std::uniform_real_distribution<double> u{0.0, 1.0};

  uint32_t Ticks(int k) const { return tick0 + static_cast<uint32_t>(k) * 25u; }
  /// True host time of sample k [ns]: 25 sensor ticks last 25·tick/(1+drift) host seconds.
  int64_t TrueNs(int k) const {
    return kHost0 + std::llround(k * 25 * kTick / (1.0 + drift_ppm * 1e-6) * 1e9);
  }
  int64_t ReceiveNs(int k) {
    double d = kMinLatency + queue(rng);
    if (u(rng) < 0.02) d += 2e-3 + 6e-3 * u(rng);
    return TrueNs(k) + std::llround(d * 1e9);
  }
};

struct Stats {
  double max_abs_err_s = 0.0;   // |stamp − (true + min latency)| after convergence
  double max_step_err_s = 0.0;  // |Δstamp − Δtrue| between consecutive samples
};

Stats RunSim(SimSensor& sim, SensorClockMapper& m, int n, int skip) {
  Stats st;
  int64_t prev_stamp = 0;
  for (int k = 0; k < n; ++k) {
    m.Observe(sim.Ticks(k), sim.ReceiveNs(k));
    const int64_t stamp = m.Map(sim.Ticks(k));
    if (k >= skip) {
      const double err = (stamp - sim.TrueNs(k)) * 1e-9 - kMinLatency;
      st.max_abs_err_s = std::max(st.max_abs_err_s, std::abs(err));
      const double step = (stamp - prev_stamp) * 1e-9 - (sim.TrueNs(k) - sim.TrueNs(k - 1)) * 1e-9;
      st.max_step_err_s = std::max(st.max_step_err_s, std::abs(step));
    }
    prev_stamp = stamp;
  }
  return st;
}

class ClockDrift : public ::testing::TestWithParam<double> {};

TEST_P(ClockDrift, LowerEnvelopeTracksDriftUnderJitter) {
  // GIVEN a sensor drifting by ±50 ppm (or not) and one-sided receive jitter of mean 200 µs
  SimSensor sim;
  sim.drift_ppm = GetParam();
  SensorClockMapper m(SensorClockParams{}, kTick, kPeriod);
  // WHEN 60 s (24000 samples) are mapped
  const Stats st = RunSim(sim, m, 24000, 800);  // judge after 2 s
  // THEN the stamps sit on the minimum-latency envelope (a least-squares fit would be ≥ 200 µs
  // late), the drift is found, and consecutive stamps are as smooth as the true sample times.
  EXPECT_EQ(m.state(), ClockState::kTracking) << m.reason();
  EXPECT_LT(st.max_abs_err_s, 5e-6) << "drift " << GetParam();
  EXPECT_LT(st.max_step_err_s, 2e-6);
  EXPECT_NEAR(m.drift_ppm(), -GetParam(), 2.0);  // fast crystal: fewer host s per sensor s
  EXPECT_EQ(m.counters().resets, 0u);
  std::printf("drift %+.0f ppm: max |err| %.2f us, max step err %.3f us, drift est %+.2f ppm\n",
              GetParam(), st.max_abs_err_s * 1e6, st.max_step_err_s * 1e6, m.drift_ppm());
}

INSTANTIATE_TEST_SUITE_P(Drifts, ClockDrift, ::testing::Values(-50.0, 0.0, 50.0));

TEST(SensorClock, CounterWrapIsNotAReset) {
  SimSensor sim;
  sim.drift_ppm = 20.0;
  sim.tick0 = 0xFFFFFFFFu - 25u * 4000u;  // wraps after 10 s
  SensorClockMapper m(SensorClockParams{}, kTick, kPeriod);
  const Stats st = RunSim(sim, m, 8000, 800);
  EXPECT_EQ(m.counters().resets, 0u);
  EXPECT_LT(st.max_abs_err_s, 5e-6);
  EXPECT_LT(st.max_step_err_s, 2e-6);
}

TEST(SensorClock, SensorRestartReinitialisesAndRecovers) {
  SimSensor sim;
  sim.drift_ppm = -30.0;
  SensorClockMapper m(SensorClockParams{}, kTick, kPeriod);
  for (int k = 0; k < 4000; ++k) m.Observe(sim.Ticks(k), sim.ReceiveNs(k));
  ASSERT_EQ(m.state(), ClockState::kTracking);
  // The sensor restarts: ticks start again near 0 while host time goes on.
  SimSensor after = sim;
  after.tick0 = 200;
  const int k_restart = 4000;
  bool reset_seen = false;
  double max_err = 0.0;
  for (int j = 0; j < 4000; ++j) {
    const int k = k_restart + j;
    const int64_t recv = sim.ReceiveNs(k);
    if (m.Observe(after.Ticks(j), recv)) {
      reset_seen = true;
      EXPECT_EQ(j, 0);
    }
    if (j == 0) {
      EXPECT_EQ(m.state(), ClockState::kStarting);
    }
    if (j > 800) {
      const double err = (m.Map(after.Ticks(j)) - sim.TrueNs(k)) * 1e-9 - kMinLatency;
      max_err = std::max(max_err, std::abs(err));
    }
  }
  EXPECT_TRUE(reset_seen);
  EXPECT_EQ(m.counters().resets, 1u);
  EXPECT_EQ(m.state(), ClockState::kTracking);
  EXPECT_LT(max_err, 5e-6);
}

TEST(SensorClock, RestartDuringAGapIsDetectedByElapsedTime) {
  SimSensor sim;
  SensorClockMapper m(SensorClockParams{}, kTick, kPeriod);
  for (int k = 0; k < 1000; ++k) m.Observe(sim.Ticks(k), sim.ReceiveNs(k));
  // 20 s of silence; the sensor restarted and has counted only 3 s since (ticks moved forward).
  EXPECT_TRUE(m.Observe(sim.Ticks(999) + 30000, sim.ReceiveNs(999 + 8000)));
  EXPECT_EQ(m.counters().resets, 1u);
  // A gap with the sensor running is no reset.
  SensorClockMapper m2(SensorClockParams{}, kTick, kPeriod);
  for (int k = 0; k < 1000; ++k) m2.Observe(sim.Ticks(k), sim.ReceiveNs(k));
  EXPECT_FALSE(m2.Observe(sim.Ticks(9000), sim.ReceiveNs(9000)));
  EXPECT_EQ(m2.counters().resets, 0u);
}

TEST(SensorClock, RepeatedTickIsIgnored) {
  SimSensor sim;
  SensorClockMapper m(SensorClockParams{}, kTick, kPeriod);
  m.Observe(sim.Ticks(0), sim.ReceiveNs(0));
  m.Observe(sim.Ticks(0), sim.ReceiveNs(1));
  EXPECT_EQ(m.counters().repeated_ticks, 1u);
  EXPECT_EQ(m.counters().resets, 0u);
}

TEST(SensorClock, TickUnitContradictingTheRateIsRejected) {
  // GIVEN data at 400 Hz with 25 ticks of 100 µs per sample but a config claiming 1 ms ticks
  SimSensor sim;
  SensorClockMapper m(SensorClockParams{}, 1e-3, kPeriod);
  for (int k = 0; k < 100; ++k) m.Observe(sim.Ticks(k), sim.ReceiveNs(k));
  // THEN the mapper refuses it and says why
  EXPECT_EQ(m.state(), ClockState::kRejected);
  EXPECT_NE(m.reason().find("tick unit or the output rate"), std::string::npos) << m.reason();
  EXPECT_GE(m.counters().check_failures, 1u);
}

TEST(SensorClock, TickUnitAndRateBothWrongIsRejectedByHostTime) {
  // 1 ms ticks and 40 Hz agree with each other (25 ticks = 25 ms) but samples arrive every 2.5 ms.
  SimSensor sim;
  SensorClockMapper m(SensorClockParams{}, 1e-3, 1.0 / 40.0);
  for (int k = 0; k < 100; ++k) m.Observe(sim.Ticks(k), sim.ReceiveNs(k));
  EXPECT_EQ(m.state(), ClockState::kRejected);
  EXPECT_NE(m.reason().find("both configured wrong"), std::string::npos) << m.reason();
}

TEST(SensorClock, ParamsValidate) {
  EXPECT_TRUE(SensorClockParams{}.Validate().ok);
  SensorClockParams p;
  p.bin_s = 20.0;
  EXPECT_FALSE(p.Validate().ok);
  p = SensorClockParams{};
  p.check_samples = 2;
  EXPECT_NE(p.Validate().reason.find("check_samples"), std::string::npos);
  p = SensorClockParams{};
  p.latency_s = -1.0;
  EXPECT_FALSE(p.Validate().ok);
}

}  // namespace
}  // namespace roamer::can
