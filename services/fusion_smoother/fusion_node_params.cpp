#include "fusion_node_params.h"

#include "roamer/config/param_table_yaml.h"

namespace roamer {

const ParamTable<FusionNodeParams>& FusionNodeParamTable() {
  using P = FusionNodeParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM(P, record_inputs, "record_inputs", "", Range::Any(), "input log path (empty: off): every input event, for an exact replay offline"),
      ROAMER_PARAM_REQUIRED(P, use_prior_state, "use_prior_state", "", Range::Any(), "restart in motion from the supervisor's state backup"),
      ROAMER_PARAM_REQUIRED(P, max_prior_age_s, "max_prior_age_s", "s", Range::OpenClosed(0, 3600), "a backup older than this (vs the newest IMU sample) is ignored"),
      ROAMER_PARAM_REQUIRED(P, follow_sensor_status, "follow_sensor_status", "", Range::Any(), "react to the supervisor's LiDAR/radar status"),
      ROAMER_PARAM(P, output_thread, "output_thread", "", Range::Any(), "publish the IMU-rate State from the IMU callback, propagated from the newest optimised node (false: from inside the solver loop, as offline)"),
      ROAMER_PARAM(P, max_input_queue, "max_input_queue", "", Range::Closed(16, 1000000), "input events waiting for the solver beyond this are dropped and counted (~2 s at 470 events/s)"),
      ROAMER_PARAM(P, status_period_s, "status_period_s", "s", Range::Closed(0.01, 10), "roamer/estimator_status period"),
  };
  return t;
}

FusionNodeParams LoadFusionNodeParams(const config::ParamReader& cfg) {
  FusionNodeParams p;
  config::LoadTable(cfg.Child("node"), FusionNodeParamTable(), &p);
  return p;
}

}  // namespace roamer
