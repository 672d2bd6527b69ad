#include "converter.h"

#include "roamer/service/service.h"

namespace roamer::imu_can_reader {

msg::Imu ToMsg(const can::ImuOutput& o, uint32_t seq) {
  msg::Imu m;
  service::FillHeader(m.header(), o.imu.stamp_ns, seq, "imu");
  for (int i = 0; i < 3; ++i) {
    m.accel_mps2()[i] = o.imu.accel_mps2[i];
    m.gyro_radps()[i] = o.imu.gyro_radps[i];
  }
  m.sensor_sample_time(o.sample_time_ticks);
  m.status(o.imu.status);
  return m;
}

can::Ros2ImuInput FromRos2(const sensor_msgs::msg::dds_::Imu_& m, int64_t receive_ns) {
  can::Ros2ImuInput in;
  in.stamp_sec = m.header().stamp().sec();
  in.stamp_nanosec = m.header().stamp().nanosec();
  in.frame_id = m.header().frame_id();
  in.gyro_radps = Vec3(m.angular_velocity().x(), m.angular_velocity().y(), m.angular_velocity().z());
  in.accel_mps2 =
      Vec3(m.linear_acceleration().x(), m.linear_acceleration().y(), m.linear_acceleration().z());
  in.gyro_cov0 = m.angular_velocity_covariance()[0];
  in.accel_cov0 = m.linear_acceleration_covariance()[0];
  in.receive_ns = receive_ns;
  return in;
}

}  // namespace roamer::imu_can_reader
