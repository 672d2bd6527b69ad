#pragma once
// The only file of the radar driver that sees both the IDL type and the core type.
#include <cstdint>

#include "roamer/core/measurements.h"
#include "roamer_msgs/RadarVelocity.h"

namespace roamer::radar_driver {

/// Core measurement → topic sample (header: stamp = dwell centre, frame "radar", writer `seq`).
msg::RadarVelocity ToMsg(const RadarVelocityMeasurement& m, uint32_t seq, float processing_ms);

}  // namespace roamer::radar_driver
