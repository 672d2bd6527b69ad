#pragma once
// The parameter tables (roamer/core/param_table.h) of the CAN area: the Xsens message set, the
// sensor clock mapper, the SocketCAN and candump sources and the ROS 2 IMU path. Keys are relative
// to the map each struct is read from in config/imu_can_reader.yaml (`xsens:`, `clock:`, ...).
// Each Validate() checks its table's ranges and then the relations between keys.
#include <cstdint>
#include <optional>
#include <string>

#include "roamer/can/candump_replay_source.h"
#include "roamer/can/ros2_imu_pipeline.h"
#include "roamer/can/sensor_clock.h"
#include "roamer/can/socketcan_source.h"
#include "roamer/can/xsens.h"
#include "roamer/core/param_table.h"

namespace roamer {
template <>
struct EnumNames<can::Ros2ImuStamp> {
  static constexpr std::pair<can::Ros2ImuStamp, const char*> kValues[] = {
      {can::Ros2ImuStamp::kHeader, "header"}, {can::Ros2ImuStamp::kMapped, "mapped"}};
};
}  // namespace roamer

namespace roamer::can {

/// CAN ids are conventionally written in hex: "0x034" or decimal "52", at most 29 bits here;
/// whether 11 bits suffice depends on `extended_id` and is XsensCanConfig::Validate's check.
struct CanIdCodec {
  static std::string Format(uint32_t id);
  static bool Parse(const std::string& text, uint32_t* id);
  static const char* Choices() { return "0x0 .. 0x1FFFFFFF"; }
  static const char* Expected() { return "a CAN id up to 0x1FFFFFFF (hex 0x.. or decimal)"; }
};
/// An id of a message the sensor may not send: absent (or `none`) when it is not enabled.
struct OptionalCanIdCodec {
  static std::string Format(const std::optional<uint32_t>& id);
  static bool Parse(const std::string& text, std::optional<uint32_t>* id);
  static const char* Choices() { return "none, 0x0 .. 0x1FFFFFFF"; }
  static const char* Expected() { return "none or a CAN id up to 0x1FFFFFFF (hex 0x.. or decimal)"; }
};

const ParamTable<XsensCanConfig>& XsensCanParamTable();
const ParamTable<SensorClockParams>& SensorClockParamTable();
/// interface and the receive settings; the ids and their length come from the Xsens table.
const ParamTable<SocketCanParams>& SocketCanParamTable();
const ParamTable<CandumpReplayParams>& CandumpReplayParamTable();
/// stamp, frame and the future bound; the clock and the rate come from `clock:` and `xsens:`.
const ParamTable<Ros2ImuParams>& Ros2ImuParamTable();

}  // namespace roamer::can
