#include "roamer/config/imu_can_yaml.h"

#include "roamer/can/param_tables.h"
#include "roamer/config/param_table_yaml.h"
#include "roamer/service/service_params.h"

namespace roamer::config {

const ParamTable<ImuCanReaderParams>& ImuCanReaderParamTable() {
  using P = ImuCanReaderParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows = {
        ROAMER_PARAM_REQUIRED(P, source, "source", "", Range::Any(), "where frames come from; its map (socketcan, candump or ros2) applies"),
    };
    AppendNested(&rows, can::XsensCanParamTable(), "xsens.", "xsens.", [](P& p) -> can::XsensCanConfig& { return p.xsens; });
    AppendNested(&rows, can::SensorClockParamTable(), "clock.", "clock.", [](P& p) -> can::SensorClockParams& { return p.clock; });
    AppendNested(&rows, can::SocketCanParamTable(), "socketcan.", "socketcan.", [](P& p) -> can::SocketCanParams& { return p.socketcan; });
    AppendNested(&rows, can::CandumpReplayParamTable(), "candump.", "candump.", [](P& p) -> can::CandumpReplayParams& { return p.candump; });
    rows.push_back(ROAMER_PARAM(P, stop_at_end, "candump.stop_at_end", "", Range::Any(), "stop the service at the end of the log"));
    rows.push_back(ROAMER_PARAM(P, wait_for_subscribers_s, "candump.wait_for_subscribers_s", "s", Range::Closed(0, 600), "hold the replay until a reader matched, at most this long (0: start at once)"));
    rows.push_back(ROAMER_PARAM(P, ros2_topic, "ros2.topic", "", Range::Any(), "absolute ROS 2 name of the sensor_msgs/Imu topic (DDS topic rt/...)"));
    AppendNested(&rows, can::Ros2ImuParamTable(), "ros2.", "ros2.", [](P& p) -> can::Ros2ImuParams& { return p.ros2; });
    return rows;
  }();
  return t;
}

Status ImuCanReaderParams::Validate() const {
  if (Status s = CheckRanges(ImuCanReaderParamTable(), *this); !s) return s;
  if (Status s = xsens.Validate(); !s) return Status::Error("xsens." + s.reason);
  if (Status s = clock.Validate(); !s) return Status::Error("clock." + s.reason);
  switch (source) {
    case ImuSource::kRos2Imu:
      if (ros2_topic.empty() || ros2_topic[0] != '/')
        return Status::Error("ros2.topic: must be an absolute ROS 2 name, got '" + ros2_topic + "'");
      // Its reasons start with "ros2." (the table's keys) or "rate_hz" (xsens.output_rate_hz).
      if (Status s = ros2.Validate(); !s) {
        if (s.reason.rfind("rate_hz", 0) == 0) return Status::Error("xsens.output_" + s.reason);
        return s;
      }
      break;
    case ImuSource::kSocketCan:
      if (Status s = socketcan.Validate(); !s) return Status::Error("socketcan." + s.reason);
      break;
    case ImuSource::kCandump:
      if (Status s = candump.Validate(); !s) return Status::Error("candump." + s.reason);
      break;
  }
  return Status::Ok();
}

ImuCanReaderParams LoadImuCanReader(const ParamReader& r) {
  ImuCanReaderParams p;
  // The ros2 map may be absent unless it is the source; every other map must be there (both
  // unused source maps are still read and range-checked, so a typo is caught before a switch).
  for (const char* map : {"xsens", "clock", "socketcan", "candump"}) (void)r.Child(map);
  LoadTable(r, ImuCanReaderParamTable(), &p);
  if (p.source == ImuSource::kRos2Imu && !r.Has("ros2")) r.Fail("ros2", "missing (source is ros2_imu)");

  p.socketcan.extended_ids = p.xsens.extended_id;
  p.socketcan.ids = {p.xsens.sample_time_id, p.xsens.group_counter_id, p.xsens.status_word_id,
                     p.xsens.rate_of_turn_id, p.xsens.acceleration_id};
  for (const auto& id : {p.xsens.delta_v_id, p.xsens.delta_q_id, p.xsens.free_acceleration_id,
                         p.xsens.temperature_id}) {
    if (id) p.socketcan.ids.push_back(*id);
  }
  p.ros2.clock = p.clock;
  p.ros2.rate_hz = p.xsens.output_rate_hz;
  ValidateOrFail(r, p);
  return p;
}

ImuCanReaderParams LoadImuCanReaderFile(const std::string& path) {
  const ParamReader r = ParamReader::FromFile(path);
  ImuCanReaderParams p = LoadImuCanReader(r);
  (void)service::LoadServiceParams(r);  // the skeleton's keys, so that Finish() checks the whole file
  r.Finish();
  return p;
}

}  // namespace roamer::config
