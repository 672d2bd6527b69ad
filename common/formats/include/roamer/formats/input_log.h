#pragma once
// Estimator input log: the exact sequence of inputs a FixedLagSmoother was fed, one event per
// line, doubles printed with 17 significant digits so a replay is bit-exact. The smoother service
// can record it (fusion_smoother.yaml: record_inputs) and the offline runner can replay it, which
// is how "the service and the offline runner give the same estimate for the same inputs in the
// same order" is tested.
//
//   I stamp_ns seq ax ay az gx gy gz status                                   ImuSample
//   L stamp_prev_ns stamp_ns seq chain px py pz r00..r22 c0..c35 quality      LidarOdometryMeasurement
//   R stamp_ns seq az el v_d v_fwd bin votes pixels valid reason              RadarVelocityMeasurement
//   A kind value stamp_ns        sensor status: kind lidar_available | lidar_degraded | radar_available
//   P stamp_ns px py pz r00..r22 vx vy vz bax bay baz bgx bgy bgz g c0..c35 v0..v8   prior state
//   D backlog behind_s           the service's load (FixedLagSmoother::SetLoad), written when its
//                                overload verdict changes: a replay degrades at the same samples
// (rotations as row-major matrices: a quaternion would not round-trip bit-exactly)
#include <cstdint>
#include <fstream>
#include <string>
#include <variant>

#include "roamer/core/measurements.h"
#include "roamer/core/status.h"

namespace roamer::formats {

struct SensorStatusEvent {
  enum class Kind : uint8_t { kLidarAvailable = 0, kLidarDegraded = 1, kRadarAvailable = 2 };
  Kind kind = Kind::kLidarAvailable;
  bool value = true;
  int64_t stamp_ns = 0;
};

/// A prior state for a restart in motion (matches estimation::EstimatorState's core fields).
struct PriorStateEvent {
  int64_t stamp_ns = 0;
  Pose3 T_world_imu;
  Vec3 v_world_mps = Vec3::Zero();
  Vec3 accel_bias_mps2 = Vec3::Zero();
  Vec3 gyro_bias_radps = Vec3::Zero();
  double gravity_mps2 = 9.80665;
  Mat6 pose_covariance_rot_pos = Mat6::Identity();
  Mat3 velocity_covariance_world = Mat3::Identity();
};

/// The service's input load as told to the smoother (degradation.h).
struct LoadEvent {
  uint32_t backlog = 0;   ///< input events waiting
  double behind_s = 0.0;  ///< how long the oldest waited [s]
};

using InputEvent = std::variant<ImuSample, LidarOdometryMeasurement, RadarVelocityMeasurement, SensorStatusEvent,
                                PriorStateEvent, LoadEvent>;

std::string FormatInputEvent(const InputEvent& e);
/// Parses one line; a reason on malformed input.
Status ParseInputEvent(const std::string& line, InputEvent* out);

class InputLogWriter {
 public:
  Status Open(const std::string& path);
  void Write(const InputEvent& e);
  void Close();
  bool is_open() const { return out_.is_open(); }

 private:
  std::ofstream out_;
};

}  // namespace roamer::formats
