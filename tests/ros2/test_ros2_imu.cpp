// sensor_msgs/Imu → host-stamped IMU samples (Ros2ImuPipeline): the CAN path's checks, header
// stamps taken as they are, sensor-clock stamps mapped with the CAN path's clock mapper.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "roamer/can/ros2_imu_pipeline.h"
#include "roamer/core/ros_conventions.h"

namespace roamer::can {
namespace {

constexpr int64_t kT0 = 1'700'000'000'000'000'000LL;
constexpr int64_t kPeriod = 2'500'000;

Ros2ImuInput Msg(int64_t stamp_ns, int64_t receive_ns, const char* frame = "imu_link") {
  Ros2ImuInput m;
  EXPECT_TRUE(NsToRosTime(stamp_ns, &m.stamp_sec, &m.stamp_nanosec));
  m.frame_id = frame;
  m.gyro_radps = Vec3(0.01, -0.02, 0.03);
  m.accel_mps2 = Vec3(0.1, 0.2, 9.81);
  m.receive_ns = receive_ns;
  return m;
}

TEST(Ros2Imu, HeaderStampsPassUnchangedAndBadMessagesAreCountedByReason) {
  Ros2ImuPipeline p({});
  std::vector<ImuOutput> out;
  p.Push(Msg(kT0, kT0 + 1'000'000), &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].imu.stamp_ns, kT0);
  EXPECT_EQ(out[0].imu.gyro_radps, Vec3(0.01, -0.02, 0.03));
  EXPECT_EQ(out[0].imu.accel_mps2, Vec3(0.1, 0.2, 9.81));
  p.Push(Msg(kT0, kT0 + 2'000'000), &out);  // duplicate stamp
  p.Push(Msg(kT0 - kPeriod, kT0 + 2'000'000), &out);  // late
  Ros2ImuInput nan = Msg(kT0 + kPeriod, kT0 + kPeriod);
  nan.gyro_radps.x() = std::numeric_limits<double>::quiet_NaN();
  p.Push(nan, &out);
  Ros2ImuInput absent = Msg(kT0 + kPeriod, kT0 + kPeriod);
  absent.accel_cov0 = -1.0;  // "no linear acceleration"
  p.Push(absent, &out);
  p.Push(Msg(kT0 + kPeriod, kT0 + kPeriod, "other_imu"), &out);
  p.Push(Msg(kT0 + kPeriod + 500'000'000, kT0 + kPeriod), &out);  // 0.5 s in the future
  Ros2ImuInput bad = Msg(kT0 + kPeriod, kT0 + kPeriod);
  bad.stamp_nanosec = 1'000'000'000u;
  p.Push(bad, &out);
  p.Push(Msg(kT0 + kPeriod, kT0 + kPeriod + 100'000), &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].imu.seq, 1u);
  const Ros2ImuCounters& c = p.counters();
  EXPECT_EQ(c.messages, 9u);
  EXPECT_EQ(c.published, 2u);
  EXPECT_EQ(c.dropped_out_of_order, 2u);
  EXPECT_EQ(c.dropped_nonfinite, 1u);
  EXPECT_EQ(c.dropped_not_provided, 1u);
  EXPECT_EQ(c.dropped_frame_mismatch, 1u);
  EXPECT_EQ(c.dropped_future, 1u);
  EXPECT_EQ(c.dropped_bad_stamp, 1u);
}

TEST(Ros2Imu, MappedSensorClockStampsLandOnTheHostClock) {
  // A driver stamping with the sensor's own clock: 1000 s behind the host and 40 ppm fast;
  // messages arrive 1 ms after the sample plus exponential jitter (mean 0.2 ms).
  Ros2ImuParams params;
  params.stamp = Ros2ImuStamp::kMapped;
  Ros2ImuPipeline p(params);
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> jitter(1.0 / 200e-6);
  std::vector<ImuOutput> out;
  std::vector<int64_t> true_ns;
  for (int i = 0; i < 4000; ++i) {  // 10 s
    const int64_t t = kT0 + i * kPeriod;
    const int64_t sensor = t - 1'000'000'000'000LL + static_cast<int64_t>(i * kPeriod * 40e-6);
    true_ns.push_back(t);
    p.Push(Msg(sensor, t + 1'000'000 + static_cast<int64_t>(jitter(rng) * 1e9)), &out);
  }
  EXPECT_EQ(p.clock_state(), ClockState::kTracking);
  // The start-up check's samples are held and released, none lost.
  ASSERT_EQ(out.size(), 4000u);
  // After the fit settled (2 s), each stamp is the true instant plus the minimum delay (1 ms)
  // to within the jitter floor.
  for (size_t i = 800; i < out.size(); ++i)
    EXPECT_NEAR(static_cast<double>(out[i].imu.stamp_ns - true_ns[i]), 1e6, 1e5) << i;
}

TEST(Ros2Imu, MappedStampsAtAnotherRateThanConfiguredAreRejected) {
  Ros2ImuParams params;
  params.stamp = Ros2ImuStamp::kMapped;
  params.rate_hz = 200.0;  // the data is 400 Hz
  Ros2ImuPipeline p(params);
  std::vector<ImuOutput> out;
  for (int i = 0; i < 200; ++i) p.Push(Msg(kT0 + i * kPeriod, kT0 + i * kPeriod + 1'000'000), &out);
  EXPECT_EQ(p.clock_state(), ClockState::kRejected);
  EXPECT_TRUE(out.empty());
  EXPECT_GT(p.counters().dropped_rejected, 0u);
}

TEST(Ros2Imu, ParamsAreValidated) {
  Ros2ImuParams p;
  EXPECT_TRUE(p.Validate());
  p.max_future_s = -1.0;
  EXPECT_FALSE(p.Validate());
  p.max_future_s = 0.1;
  p.rate_hz = 0.0;
  EXPECT_FALSE(p.Validate());
}

}  // namespace
}  // namespace roamer::can
