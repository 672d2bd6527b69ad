#pragma once
// Ros2ImuPipeline: ROS 2 sensor_msgs/Imu messages (as plain data: no DDS here) in, host-stamped
// ImuOutputs out, with the CAN path's checks and counters: non-finite values and stamps that do
// not increase are dropped, and the stamp is either taken as it is or mapped like the CAN path's.
//
// Stamps. A ROS 2 driver stamps header.stamp with ROS time, which is the host clock (the same
// CLOCK_REALTIME as ours) unless the driver uses the sensor's own time:
//   - kHeader: the header stamp is the sample time on the host clock; stamps more than
//     max_future_s after the reception time are dropped (a driver on another clock).
//   - kMapped: the header stamp is a sensor clock; it goes through the SensorClockMapper as the
//     CAN path's SampleTime does (µs ticks of the stamp, mod 2³²: the u32 counter wraps every
//     71.6 min, which the mapper's modular differences absorb), with the same start-up rate check
//     (median stamp increment and median reception increment vs 1 / vehicle imu.rate_hz), the
//     same reset detection and the same holding of the check's samples.
//
// A covariance whose element 0 is -1 means "not provided" (sensor_msgs/Imu): a message without
// angular velocity or linear acceleration is dropped. The orientation is not used. The frame:
// our IMU frame is ROS's REP 103 body frame (x forward, y left, z up); header.frame_id must be the
// configured one, or the first message's when none is configured (a change is dropped, counted).
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "roamer/can/sensor_clock.h"
#include "roamer/can/xsens_imu_pipeline.h"
#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::can {

/// The fields of sensor_msgs/Imu used, as received, with the host reception time.
struct Ros2ImuInput {
  int32_t stamp_sec = 0;                 ///< header.stamp.sec [s]
  uint32_t stamp_nanosec = 0;            ///< header.stamp.nanosec [ns], < 1e9
  std::string frame_id;                  ///< header.frame_id
  Vec3 gyro_radps = Vec3::Zero();        ///< angular_velocity [rad/s]
  Vec3 accel_mps2 = Vec3::Zero();        ///< linear_acceleration (specific force) [m/s²]
  double gyro_cov0 = 0.0;                ///< angular_velocity_covariance[0]; -1 = not provided
  double accel_cov0 = 0.0;               ///< linear_acceleration_covariance[0]; -1 = not provided
  int64_t receive_ns = 0;                ///< host time the message arrived [ns]
};

enum class Ros2ImuStamp : uint8_t { kHeader = 0, kMapped = 1 };
const char* ToString(Ros2ImuStamp s);

struct Ros2ImuParams {
  Ros2ImuStamp stamp = Ros2ImuStamp::kHeader;
  std::string frame_id;        ///< expected header.frame_id; empty = the first message's
  double max_future_s = 0.1;   ///< kHeader: a stamp later than reception + this is dropped [s]
  double rate_hz = 400.0;      ///< nominal output rate (vehicle imu.rate_hz): kMapped's check [Hz]
  SensorClockParams clock;     ///< kMapped: the mapper's settings (as the CAN path's `clock:`)
  Status Validate() const;
};

struct Ros2ImuCounters {
  uint64_t messages = 0;               ///< every Push()
  uint64_t published = 0;              ///< samples output
  uint64_t dropped_bad_stamp = 0;      ///< nanosec ≥ 1e9 or negative time
  uint64_t dropped_not_provided = 0;   ///< angular velocity or acceleration marked absent (-1)
  uint64_t dropped_nonfinite = 0;      ///< NaN/Inf in a used value
  uint64_t dropped_frame_mismatch = 0; ///< header.frame_id not the expected one
  uint64_t dropped_future = 0;         ///< kHeader: stamp beyond reception + max_future_s
  uint64_t dropped_out_of_order = 0;   ///< stamp not after the previous output's (duplicates too)
  uint64_t dropped_rejected = 0;       ///< kMapped: the rate check says the config contradicts data
  uint64_t dropped_clock_reset = 0;    ///< kMapped: held start-up samples discarded by a reset
};

class Ros2ImuPipeline {
 public:
  /// `params` must be valid (asserted).
  explicit Ros2ImuPipeline(const Ros2ImuParams& params);

  /// Feeds one message; appends the samples it releases (0, 1, or the held start-up samples).
  void Push(const Ros2ImuInput& in, std::vector<ImuOutput>* out);

  const Ros2ImuCounters& counters() const { return counters_; }
  /// kMapped: the mapper's state and counters; kHeader: always kTracking, no counts.
  ClockState clock_state() const;
  const std::string& clock_reason() const { return clock_.reason(); }
  const ClockCounters& clock_counters() const { return clock_.counters(); }
  const Ros2ImuParams& params() const { return params_; }

 private:
  void Release(ImuOutput o, std::vector<ImuOutput>* out);

  Ros2ImuParams params_;
  SensorClockMapper clock_;
  Ros2ImuCounters counters_;
  std::string frame_id_;
  std::deque<ImuOutput> held_;  // kMapped: samples waiting for the rate check
  bool have_last_stamp_ = false;
  int64_t last_stamp_ns_ = 0;
  uint32_t seq_ = 0;
};

}  // namespace roamer::can
