#include "roamer/config/imu_can_yaml.h"
#include "roamer/service/realtime.h"

#include <cerrno>
#include <cstdlib>

namespace roamer::config {
namespace {

// CAN ids are conventionally written in hex; YAML would otherwise need them in decimal.
uint32_t ParseCanId(const ParamReader& r, const std::string& key) {
  std::string text;
  r.Get(key, &text);
  if (text.empty()) r.Fail(key, "expected a CAN id (e.g. 0x034), got ''");
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const char* begin = text.c_str() + (hex ? 2 : 0);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(begin, &end, hex ? 16 : 10);
  if (errno != 0 || end == begin || *end != '\0' || text[0] == '-' || v > 0x1FFFFFFFull) {
    r.Fail(key, "expected a CAN id up to 0x1FFFFFFF (hex 0x.. or decimal), got '" + text + "'");
  }
  return static_cast<uint32_t>(v);
}

std::optional<uint32_t> OptionalCanId(const ParamReader& r, const std::string& key) {
  if (!r.Has(key)) return std::nullopt;
  return ParseCanId(r, key);
}

}  // namespace

Status ImuCanReaderParams::Validate() const {
  if (source != "socketcan" && source != "candump" && source != "ros2_imu") {
    return Status::Error("source must be 'socketcan', 'candump' or 'ros2_imu', got '" + source +
                         "'");
  }
  if (Status s = xsens.Validate(); !s) return Status::Error("xsens: " + s.reason);
  if (Status s = clock.Validate(); !s) return Status::Error("clock: " + s.reason);
  if (!(wait_for_subscribers_s >= 0.0 && wait_for_subscribers_s <= 600.0)) {
    return Status::Error("candump: wait_for_subscribers_s must be in [0, 600]");
  }
  if (source == "ros2_imu") {
    if (ros2_topic.empty() || ros2_topic[0] != '/')
      return Status::Error("ros2: topic must be an absolute ROS 2 name, got '" + ros2_topic + "'");
    if (Status s = ros2.Validate(); !s) return Status::Error(s.reason);
  } else if (source == "socketcan") {
    if (Status s = socketcan.Validate(); !s) return Status::Error("socketcan: " + s.reason);
  } else {
    if (Status s = candump.Validate(); !s) return Status::Error("candump: " + s.reason);
  }
  return Status::Ok();
}

ImuCanReaderParams LoadImuCanReader(const ParamReader& r) {
  ImuCanReaderParams p;
  r.Get("source", &p.source);

  const ParamReader x = r.Child("xsens");
  x.Get("extended_id", &p.xsens.extended_id);
  p.xsens.sample_time_id = ParseCanId(x, "ids.sample_time");
  p.xsens.group_counter_id = ParseCanId(x, "ids.group_counter");
  p.xsens.status_word_id = ParseCanId(x, "ids.status_word");
  p.xsens.rate_of_turn_id = ParseCanId(x, "ids.rate_of_turn");
  p.xsens.acceleration_id = ParseCanId(x, "ids.acceleration");
  p.xsens.delta_v_id = OptionalCanId(x, "ids.delta_v");
  p.xsens.delta_q_id = OptionalCanId(x, "ids.delta_q");
  p.xsens.free_acceleration_id = OptionalCanId(x, "ids.free_acceleration");
  p.xsens.temperature_id = OptionalCanId(x, "ids.temperature");
  x.Get("accel_lsb_mps2", &p.xsens.accel_lsb_mps2);
  x.Get("gyro_lsb_radps", &p.xsens.gyro_lsb_radps);
  x.GetOr("delta_v_lsb_mps", &p.xsens.delta_v_lsb_mps);
  x.GetOr("delta_q_lsb", &p.xsens.delta_q_lsb);
  x.GetOr("free_accel_lsb_mps2", &p.xsens.free_accel_lsb_mps2);
  x.GetOr("temperature_lsb_degc", &p.xsens.temperature_lsb_degc);
  x.Get("sample_time_tick_s", &p.xsens.sample_time_tick_s);
  x.Get("output_rate_hz", &p.xsens.output_rate_hz);
  if (Status s = p.xsens.Validate(); !s) r.Fail("xsens", s.reason);

  const ParamReader c = r.Child("clock");
  c.GetOr("window_s", &p.clock.window_s);
  c.GetOr("bin_s", &p.clock.bin_s);
  c.GetOr("max_drift_ppm", &p.clock.max_drift_ppm);
  c.GetOr("reset_threshold_s", &p.clock.reset_threshold_s);
  c.GetOr("check_samples", &p.clock.check_samples);
  c.GetOr("period_tolerance", &p.clock.period_tolerance);
  c.GetOr("latency_s", &p.clock.latency_s);
  if (Status s = p.clock.Validate(); !s) r.Fail("clock", s.reason);

  // Both source sections are read (and checked) whichever is selected, so a typo in the unused
  // one is caught before someone switches to it.
  const ParamReader sc = r.Child("socketcan");
  sc.Get("interface", &p.socketcan.interface);
  sc.GetOr("receive_error_frames", &p.socketcan.receive_error_frames);
  sc.GetOr("receive_buffer_bytes", &p.socketcan.receive_buffer_bytes);
  sc.GetOr("reconnect_min_s", &p.socketcan.reconnect_min_s);
  sc.GetOr("reconnect_max_s", &p.socketcan.reconnect_max_s);
  p.socketcan.extended_ids = p.xsens.extended_id;
  p.socketcan.ids = {p.xsens.sample_time_id, p.xsens.group_counter_id, p.xsens.status_word_id,
                     p.xsens.rate_of_turn_id, p.xsens.acceleration_id};
  for (const auto& id : {p.xsens.delta_v_id, p.xsens.delta_q_id, p.xsens.free_acceleration_id,
                         p.xsens.temperature_id}) {
    if (id) p.socketcan.ids.push_back(*id);
  }

  const ParamReader cd = r.Child("candump");
  cd.Get("path", &p.candump.path);
  cd.GetOr("rate_factor", &p.candump.rate_factor);
  cd.GetOr("start_offset_s", &p.candump.start_offset_s);
  cd.GetOr("duration_s", &p.candump.duration_s);
  cd.GetOr("start_at_unix_s", &p.candump.start_at_unix_s);
  cd.GetOr("restamp_to_now", &p.candump.restamp_to_now);
  cd.GetOr("stop_at_end", &p.stop_at_end);
  cd.GetOr("wait_for_subscribers_s", &p.wait_for_subscribers_s);

  p.ros2.clock = p.clock;
  p.ros2.rate_hz = p.xsens.output_rate_hz;
  if (r.Has("ros2")) {
    const ParamReader ros = r.Child("ros2");
    ros.GetOr("topic", &p.ros2_topic);
    std::string stamp = can::ToString(p.ros2.stamp);
    ros.GetOr("stamp", &stamp);
    if (stamp == "header") {
      p.ros2.stamp = can::Ros2ImuStamp::kHeader;
    } else if (stamp == "mapped") {
      p.ros2.stamp = can::Ros2ImuStamp::kMapped;
    } else {
      ros.Fail("stamp", "expected 'header' or 'mapped', got '" + stamp + "'");
    }
    ros.GetOr("frame_id", &p.ros2.frame_id);
    ros.GetOr("max_future_s", &p.ros2.max_future_s);
  } else if (p.source == "ros2_imu") {
    r.Fail("ros2", "missing (source is ros2_imu)");
  }

  if (Status s = p.Validate(); !s) {
    const std::string key =
        p.source != "socketcan" && p.source != "candump" && p.source != "ros2_imu"
            ? "source"
            : (p.source == "ros2_imu" ? "ros2" : p.source);
    r.Fail(key, s.reason);
  }
  return p;
}

ImuCanReaderParams LoadImuCanReaderFile(const std::string& path) {
  const ParamReader r = ParamReader::FromFile(path);
  ImuCanReaderParams p = LoadImuCanReader(r);
  if (r.Has("service")) {
    // The service skeleton owns these (RunService reads them); read them here too so Finish()
    // flags only keys nobody reads.
    const ParamReader svc = r.Child("service");
    int domain_id = 0;
    double health_period_s = 1.0;
    std::string text;
    svc.GetOr("domain_id", &domain_id);
    svc.GetOr("health_period_s", &health_period_s);
    svc.GetOr("log_level", &text);
    svc.GetOr("profiles_file", &text);
    (void)service::LoadRealtimeParams(svc);
  }
  r.Finish();
  return p;
}

}  // namespace roamer::config
