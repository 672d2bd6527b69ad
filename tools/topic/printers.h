#pragma once
// One-line text renderings of every ROAMER topic type, for `roamer_topic echo`.
#include <string>

#include "roamer_msgs/EstimatorStatus.h"
#include "roamer_msgs/Health.h"
#include "roamer_msgs/Imu.h"
#include "roamer_msgs/LidarOdometry.h"
#include "roamer_msgs/RadarVelocity.h"
#include "roamer_msgs/State.h"

namespace roamer::topic {

std::string Print(const msg::Imu& m);
std::string Print(const msg::RadarVelocity& m);
std::string Print(const msg::LidarOdometry& m);
std::string Print(const msg::State& m);
std::string Print(const msg::SensorStatus& m);
std::string Print(const msg::EstimatorStatus& m);
std::string Print(const msg::ServiceHealth& m);

}  // namespace roamer::topic
