#pragma once
// YAML → SmootherParams (the `smoother:` map of config/fusion_smoother.yaml).
#include "roamer/config/param_reader.h"
#include "roamer/estimation/smoother_params.h"

namespace roamer::config {

/// Fills SmootherParams from a reader rooted at the `smoother:` map; every key is optional (the
/// in-class defaults hold) except none; enum values are checked; Validate() failures throw
/// ConfigError naming the key. The caller Finish()es the reader.
estimation::SmootherParams LoadSmoother(const ParamReader& r);

}  // namespace roamer::config
