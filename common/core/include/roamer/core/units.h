#pragma once
// Unit conversions: files and people speak degrees, the code radians.
#include <cmath>

namespace roamer {

constexpr double kRadPerDeg = M_PI / 180.0;

}  // namespace roamer
