#pragma once
// Deterministic sample contents shared by the test publisher and the subscriber test.
#include "roamer_msgs/Health.h"
#include "roamer_msgs/Imu.h"
#include "roamer_msgs/LidarOdometry.h"
#include "roamer_msgs/RadarVelocity.h"
#include "roamer_msgs/State.h"

namespace roamer::test {

inline void FillHead(msg::MessageHeader& h, uint32_t i, const char* frame) {
  h.stamp_ns(1700000000000000000LL + i * 2500000LL);
  h.publish_stamp_ns(h.stamp_ns() + 1000);
  h.seq(i);
  h.frame_id(frame);
}
inline msg::Imu MakeImu(uint32_t i) {
  msg::Imu m;
  FillHead(m.header(), i, "imu");
  m.accel_mps2({0.1 * i, -1.0, 9.80859375});
  m.gyro_radps({0.001 * i, 0.002, -0.003});
  m.status(0x3);
  return m;
}
inline msg::RadarVelocity MakeRadar(uint32_t i) {
  msg::RadarVelocity m;
  FillHead(m.header(), i, "radar");
  m.azimuth_rad(-0.5 + 0.01 * i);
  m.radial_speed_mps(-5.0 - 0.1 * i);
  m.forward_speed_mps(6.0);
  m.doppler_bin(200 + i);
  m.votes(9);
  m.valid(i % 2 == 0);
  m.reject_reason(i % 2 == 0 ? msg::RADAR_OK : msg::RADAR_NO_CONSENSUS);
  return m;
}
inline msg::LidarOdometry MakeLidar(uint32_t i) {
  msg::LidarOdometry m;
  FillHead(m.header(), i, "imu");
  m.stamp_prev_ns(m.header().stamp_ns() - 100000000LL);
  m.chain_id(2);
  m.p_prev_curr_m({1.0 + i, 0.0, 0.01});
  m.q_prev_curr_xyzw({0.0, 0.0, 0.0087, 0.99996});
  std::array<double, 36> cov{};
  for (int k = 0; k < 6; ++k) cov[k * 7] = 1e-4 * (k + 1);
  m.covariance(cov);
  m.quality(0.9f);
  return m;
}
inline msg::State MakeState(uint32_t i) {
  msg::State m;
  FillHead(m.header(), i, "world");
  m.p_world_imu_m({10.0 + i, 20.0, -1.0});
  m.q_world_imu_xyzw({0.0, 0.0, 0.0, 1.0});
  m.v_body_mps({12.0, 0.1, -0.05});
  m.mode(msg::MODE_LRI);
  m.flags(msg::STATE_FLAG_SMOOTHED);
  return m;
}
inline msg::SensorStatus MakeStatus(uint32_t i) {
  msg::SensorStatus m;
  FillHead(m.header(), i, "");
  msg::SensorState s;
  s.sensor("lidar");
  s.state(msg::SENSOR_DROPOUT);
  s.since_ns(1700000000000000000LL + i);
  s.reason("no odometry for 0.26 s");
  m.sensors().push_back(s);
  return m;
}
inline msg::ServiceHealth MakeHealth(uint32_t i) {
  msg::ServiceHealth m;
  FillHead(m.header(), i, "");
  m.service("test_publisher");
  m.pid(42);
  m.state(msg::SERVICE_RUNNING);
  msg::Counter c;
  c.name("published");
  c.value(i);
  m.counters().push_back(c);
  return m;
}

}  // namespace roamer::test
