#pragma once
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/core/vehicle.h"

namespace roamer::config {

/// Fills VehicleParams from a reader rooted at the vehicle file; validates; throws ConfigError.
VehicleParams LoadVehicle(const ParamReader& r);
/// Convenience: loads and Finish()es a whole vehicle file.
VehicleParams LoadVehicleFile(const std::string& path);

}  // namespace roamer::config
