#pragma once
// Loader for config/imu_can_reader.yaml: the frame source, the Xsens CAN message set and the
// sensor clock mapping of the IMU/CAN reader.
#include <string>

#include "roamer/can/candump_replay_source.h"
#include "roamer/can/ros2_imu_pipeline.h"
#include "roamer/can/sensor_clock.h"
#include "roamer/can/socketcan_source.h"
#include "roamer/can/xsens.h"
#include "roamer/config/param_reader.h"
#include "roamer/core/param_table.h"
#include "roamer/core/status.h"

namespace roamer::config {

/// Where the IMU samples come from: decides which of the socketcan / candump / ros2 maps applies.
enum class ImuSource { kSocketCan, kCandump, kRos2Imu };

}  // namespace roamer::config

namespace roamer {
template <>
struct EnumNames<config::ImuSource> {
  static constexpr std::pair<config::ImuSource, const char*> kValues[] = {
      {config::ImuSource::kSocketCan, "socketcan"},
      {config::ImuSource::kCandump, "candump"},
      {config::ImuSource::kRos2Imu, "ros2_imu"}};
};
}  // namespace roamer

namespace roamer::config {

/// Everything the imu_can_reader service needs besides the common `service:` keys.
struct ImuCanReaderParams {
  ImuSource source = ImuSource::kSocketCan;
  can::SocketCanParams socketcan;       ///< used if source == "socketcan" (ids from xsens)
  can::CandumpReplayParams candump;     ///< used if source == "candump"
  bool stop_at_end = true;              ///< candump: stop the service when the log is done
  double wait_for_subscribers_s = 0.0;  ///< candump: hold the replay until a reader matched,
                                        ///< at most this long [s] (0: start at once)
  can::XsensCanConfig xsens;            ///< message ids, id length, scales, tick, rate
  can::SensorClockParams clock;         ///< SampleTime → host clock estimator
  std::string ros2_topic = "/imu/data"; ///< ros2_imu: absolute ROS 2 topic of sensor_msgs/Imu
  can::Ros2ImuParams ros2;              ///< ros2_imu: stamps and frame (clock, rate from above)

  /// The table's ranges, then the source's own block (reasons start with the table key).
  Status Validate() const;
};

/// Every key of config/imu_can_reader.yaml besides `service:` (keys relative to the file's root):
/// the Xsens message set (CAN ids in hex or decimal), the clock, the three source blocks.
const ParamTable<ImuCanReaderParams>& ImuCanReaderParamTable();

/// Reads the non-`service` keys of an imu_can_reader file (the caller Finish()es the reader).
/// CAN ids may be written in hex ("0x034") or decimal. Throws ConfigError naming file and key.
ImuCanReaderParams LoadImuCanReader(const ParamReader& r);
/// Convenience for tests and tools: loads and Finish()es a whole file (its `service:` keys too).
ImuCanReaderParams LoadImuCanReaderFile(const std::string& path);

}  // namespace roamer::config
