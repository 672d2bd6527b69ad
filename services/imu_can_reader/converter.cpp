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

ImuSample FromMsg(const msg::Imu& m) {
  ImuSample s;
  s.stamp_ns = m.header().stamp_ns();
  s.seq = m.header().seq();
  for (int i = 0; i < 3; ++i) {
    s.accel_mps2[i] = m.accel_mps2()[i];
    s.gyro_radps[i] = m.gyro_radps()[i];
  }
  s.status = m.status();
  return s;
}

}  // namespace roamer::imu_can_reader
