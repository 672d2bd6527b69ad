#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include "roamer/can/param_tables.h"

namespace roamer::can {

std::string CanIdCodec::Format(uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03X", static_cast<unsigned>(id));
  return buf;
}

bool CanIdCodec::Parse(const std::string& text, uint32_t* id) {
  if (text.empty() || text[0] == '-' || text[0] == '+') return false;
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const char* begin = text.c_str() + (hex ? 2 : 0);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(begin, &end, hex ? 16 : 10);
  if (errno != 0 || end == begin || *end != '\0' || v > 0x1FFFFFFFull) return false;
  *id = static_cast<uint32_t>(v);
  return true;
}

std::string OptionalCanIdCodec::Format(const std::optional<uint32_t>& id) {
  return id ? CanIdCodec::Format(*id) : "none";
}

bool OptionalCanIdCodec::Parse(const std::string& text, std::optional<uint32_t>* id) {
  if (text == "none") {
    id->reset();
    return true;
  }
  uint32_t v = 0;
  if (!CanIdCodec::Parse(text, &v)) return false;
  *id = v;
  return true;
}

const ParamTable<XsensCanConfig>& XsensCanParamTable() {
  using P = XsensCanConfig;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, extended_id, "extended_id", "", Range::Any(), "ids are 29-bit (CAN 2.0B) instead of 11-bit"),
      Required(ROAMER_PARAM_CODEC(P, sample_time_id, "ids.sample_time", "", "SampleTimeFine message id (u32)", CanIdCodec)),
      Required(ROAMER_PARAM_CODEC(P, group_counter_id, "ids.group_counter", "", "GroupCounter message id (u16)", CanIdCodec)),
      Required(ROAMER_PARAM_CODEC(P, status_word_id, "ids.status_word", "", "StatusWord message id (u32)", CanIdCodec)),
      Required(ROAMER_PARAM_CODEC(P, rate_of_turn_id, "ids.rate_of_turn", "", "RateOfTurn message id (3 x i16)", CanIdCodec)),
      Required(ROAMER_PARAM_CODEC(P, acceleration_id, "ids.acceleration", "", "Acceleration message id (3 x i16)", CanIdCodec)),
      ROAMER_PARAM_CODEC(P, delta_v_id, "ids.delta_v", "", "DeltaV message id, if enabled on the sensor (then every sample carries it)", OptionalCanIdCodec),
      ROAMER_PARAM_CODEC(P, delta_q_id, "ids.delta_q", "", "DeltaQ message id, if enabled", OptionalCanIdCodec),
      ROAMER_PARAM_CODEC(P, free_acceleration_id, "ids.free_acceleration", "", "FreeAcceleration message id, if enabled", OptionalCanIdCodec),
      ROAMER_PARAM_CODEC(P, temperature_id, "ids.temperature", "", "Temperature message id, if enabled", OptionalCanIdCodec),
      ROAMER_PARAM_REQUIRED(P, accel_lsb_mps2, "accel_lsb_mps2", "m/s^2", Range::OpenClosed(0, 1), "Acceleration scale per LSB (2^-8)"),
      ROAMER_PARAM_REQUIRED(P, gyro_lsb_radps, "gyro_lsb_radps", "rad/s", Range::OpenClosed(0, 1), "RateOfTurn scale per LSB (2^-9)"),
      ROAMER_PARAM(P, delta_v_lsb_mps, "delta_v_lsb_mps", "m/s", Range::OpenClosed(0, 1), "DeltaV scale per LSB"),
      ROAMER_PARAM(P, delta_q_lsb, "delta_q_lsb", "", Range::OpenClosed(0, 1), "DeltaQ component scale per LSB (2^-15)"),
      ROAMER_PARAM(P, free_accel_lsb_mps2, "free_accel_lsb_mps2", "m/s^2", Range::OpenClosed(0, 1), "FreeAcceleration scale per LSB"),
      ROAMER_PARAM(P, temperature_lsb_degc, "temperature_lsb_degc", "degC", Range::OpenClosed(0, 1), "Temperature scale per LSB"),
      ROAMER_PARAM_REQUIRED(P, sample_time_tick_s, "sample_time_tick_s", "s", Range::OpenClosed(0, 1), "SampleTimeFine tick (10 kHz counter: 1e-4); at most one output period"),
      ROAMER_PARAM_REQUIRED(P, output_rate_hz, "output_rate_hz", "Hz", Range::OpenClosed(0, 2000), "configured output rate (the MTi gives at most 2 kHz); checked against the data at start-up"),
  };
  return t;
}

const ParamTable<SensorClockParams>& SensorClockParamTable() {
  using P = SensorClockParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, window_s, "window_s", "s", Range::OpenClosed(0, 3600), "sliding window of the lower-envelope (minimum-delay) line fit"),
      ROAMER_PARAM(P, bin_s, "bin_s", "s", Range::OpenClosed(0, 1800), "min-filter bin length (at most half of window_s)"),
      ROAMER_PARAM(P, max_drift_ppm, "max_drift_ppm", "ppm", Range::OpenClosed(0, 1e5), "the fitted rate is clamped to 1 +- this"),
      ROAMER_PARAM(P, reset_threshold_s, "reset_threshold_s", "s", Range::OpenClosed(0, 3600), "|dsensor - dhost| above this re-initialises (sensor restart)"),
      ROAMER_PARAM(P, check_samples, "check_samples", "", Range::Closed(4, 100000), "increments used by the tick-unit / rate check"),
      ROAMER_PARAM(P, period_tolerance, "period_tolerance", "", Range::Open(0, 1), "relative period mismatch the check allows"),
      ROAMER_PARAM(P, latency_s, "latency_s", "s", Range::Closed(0, 1), "known constant transport latency subtracted"),
  };
  return t;
}

const ParamTable<SocketCanParams>& SocketCanParamTable() {
  using P = SocketCanParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, interface, "interface", "", Range::Any(), "SocketCAN interface name (1..15 characters)"),
      ROAMER_PARAM(P, receive_error_frames, "receive_error_frames", "", Range::Any(), "count bus-off / controller / protocol error frames (CAN_RAW_ERR_FILTER)"),
      ROAMER_PARAM(P, receive_buffer_bytes, "receive_buffer_bytes", "bytes", Range::Closed(0, 1 << 30), "SO_RCVBUF (0: kernel default)"),
      ROAMER_PARAM(P, reconnect_min_s, "reconnect_min_s", "s", Range::OpenClosed(0, 3600), "first re-open delay after the interface went down"),
      ROAMER_PARAM(P, reconnect_max_s, "reconnect_max_s", "s", Range::OpenClosed(0, 3600), "backoff cap (>= reconnect_min_s)"),
  };
  return t;
}

const ParamTable<CandumpReplayParams>& CandumpReplayParamTable() {
  using P = CandumpReplayParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, path, "path", "", Range::Any(), "candump -l log to replay (source candump: not empty)"),
      ROAMER_PARAM(P, rate_factor, "rate_factor", "", Range::Closed(0, 1000), "1 real time, 2 twice as fast, 0 as fast as possible"),
      ROAMER_PARAM(P, start_offset_s, "start_offset_s", "s", Range::Closed(0, 1e9), "skip the log's first seconds"),
      ROAMER_PARAM(P, start_at_unix_s, "start_at_unix_s", "s", Range::Closed(0, 1e11), "host time at which log time first + start_offset_s is due (0: when the replay starts)"),
      ROAMER_PARAM(P, duration_s, "duration_s", "s", Range::Closed(0, 1e9), "replay only this much log time (0: all)"),
      ROAMER_PARAM(P, restamp_to_now, "restamp_to_now", "", Range::Any(), "shift stamps so the first replayed frame is now"),
  };
  return t;
}

const ParamTable<Ros2ImuParams>& Ros2ImuParamTable() {
  using P = Ros2ImuParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, stamp, "stamp", "", Range::Any(), "header: header.stamp is host (ROS) time; mapped: a sensor clock, mapped as SampleTime is"),
      ROAMER_PARAM(P, frame_id, "frame_id", "", Range::Any(), "expected header.frame_id; empty: the first message's (a change is dropped)"),
      ROAMER_PARAM(P, max_future_s, "max_future_s", "s", Range::Closed(0, 60), "stamp header: a stamp later than the arrival + this is dropped"),
  };
  return t;
}

}  // namespace roamer::can
