#pragma once
// Topic samples → core measurements: the one conversion of each message type, with its checks,
// used by every subscriber. A sample that cannot be a measurement is refused (false), never
// repaired; the caller drops and counts it.
#include "roamer/core/measurements.h"
#include "roamer_msgs/Imu.h"
#include "roamer_msgs/LidarOdometry.h"
#include "roamer_msgs/RadarVelocity.h"

namespace roamer::convert {

/// Largest |‖q‖ − 1| of a received quaternion accepted (then normalised): a unit quaternion sent
/// as doubles comes back within 1e-15; anything off by more was never a rotation.
inline constexpr double kQuatUnitTol = 1e-3;

ImuSample FromMsg(const msg::Imu& m);
/// false if the quaternion is not unit within kQuatUnitTol (or not finite).
bool FromMsg(const msg::LidarOdometry& m, LidarOdometryMeasurement* out);
/// An unknown reject reason becomes kMalformed.
RadarVelocityMeasurement FromMsg(const msg::RadarVelocity& m);

}  // namespace roamer::convert
