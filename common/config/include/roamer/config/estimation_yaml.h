#pragma once
// YAML → SmootherParams (the `smoother:` map of config/fusion_smoother.yaml).
#include "roamer/config/param_reader.h"
#include "roamer/estimation/smoother_params.h"

namespace roamer::config {

/// Fills SmootherParams from a reader rooted at the `smoother:` map through SmootherParamTable():
/// every key optional (the in-class defaults hold), ranges and enum names checked, Validate()
/// failures thrown as ConfigError naming the key. The caller Finish()es the reader.
estimation::SmootherParams LoadSmoother(const ParamReader& r);

}  // namespace roamer::config
