#pragma once
// The only file of this service that sees both IDL types and core types.
#include "roamer/core/measurements.h"
#include "roamer/estimation/estimator_state.h"
#include "roamer/formats/input_log.h"
#include "roamer_msgs/Imu.h"
#include "roamer_msgs/LidarOdometry.h"
#include "roamer_msgs/RadarVelocity.h"
#include "roamer_msgs/State.h"

namespace roamer::fusion {

// Imu, LidarOdometry and RadarVelocity samples: roamer/convert/convert.h (every subscriber's).
/// State → prior for a restart in motion; false if not finite or not a unit quaternion.
bool FromMsg(const msg::State& m, formats::PriorStateEvent* out);
void ToMsg(const estimation::EstimatorState& s, uint32_t seq, msg::State* out);

}  // namespace roamer::fusion
