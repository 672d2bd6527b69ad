#pragma once
// The restart prior as the input log records it (formats::PriorStateEvent: the smoother service
// logs the state backup it starts from, the offline runner replays or emulates it) and as the
// smoother takes it (EstimatorState). One conversion each way, for the service and the tools.
#include "roamer/estimation/estimator_state.h"
#include "roamer/formats/input_log.h"

namespace roamer::estimation {

EstimatorState FromPriorEvent(const formats::PriorStateEvent& p);
formats::PriorStateEvent ToPriorEvent(const EstimatorState& s);

}  // namespace roamer::estimation
