#include "roamer/supervision/param_tables.h"

namespace roamer::supervision {

const ParamTable<SensorMonitorParams>& SensorMonitorParamTable() {
  using P = SensorMonitorParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, timeout_s, "timeout_s", "s", Range::Open(0, 60), "silence longer than this is a dropout (e.g. 2.5 periods)"),
      ROAMER_PARAM_REQUIRED(P, recover_count, "recover_count", "", Range::Closed(1, 100000), "consecutive timely messages to leave RECOVERING"),
      ROAMER_PARAM(P, rate_window_s, "rate_window_s", "s", Range::OpenClosed(0, 600), "window of the reported message rate (bound: 600 s)"),
      ROAMER_PARAM(P, late_lag_s, "late_lag_s", "s", Range::Open(0, 60), "arrival - stamp above this is late"),
      ROAMER_PARAM(P, silent_timeout_s, "silent_timeout_s", "s", Range::ClosedOpen(0, 600), "silence of a late sensor (or on a starved host) before a dropout (>= timeout_s)"),
  };
  return t;
}

const ParamTable<LidarConsistencyParams>& LidarConsistencyParamTable() {
  using P = LidarConsistencyParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, window_s, "window_s", "s", Range::OpenClosed(0, 600), "averaging window of both speeds (bound: 600 s)"),
      ROAMER_PARAM_REQUIRED(P, abs_tol_mps, "abs_tol_mps", "m/s", Range::Closed(0, 100), "absolute tolerance on the speed difference (bound: 100 m/s)"),
      ROAMER_PARAM_REQUIRED(P, rel_tol, "rel_tol", "", Range::Closed(0, 10), "relative tolerance (fraction of the radar's forward speed; bound: 10)"),
      ROAMER_PARAM_REQUIRED(P, hold_s, "hold_s", "s", Range::Closed(0, 600), "inconsistency must persist this long before DEGRADED (bound: 600 s)"),
      ROAMER_PARAM_REQUIRED(P, clear_s, "clear_s", "s", Range::Closed(0, 600), "consistency must persist this long to clear (bound: 600 s)"),
      ROAMER_PARAM_REQUIRED(P, min_samples, "min_samples", "", Range::Closed(1, 100000), "LiDAR steps and radar beams needed in the window"),
  };
  return t;
}

const ParamTable<StampSkewParams>& StampSkewParamTable() {
  using P = StampSkewParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, window_s, "window_s", "s", Range::OpenClosed(0, 600), "median over the samples that arrived in this window (bound: 600 s)"),
      ROAMER_PARAM_REQUIRED(P, min_samples, "min_samples", "", Range::Closed(1, 100000), "fewer in the window: no verdict"),
      ROAMER_PARAM_REQUIRED(P, max_ahead_s, "max_ahead_s", "s", Range::Closed(0, 60), "median lag below -max_ahead_s: the stamping host's clock is ahead (bound: 60 s)"),
      ROAMER_PARAM_REQUIRED(P, max_lag_s, "max_lag_s", "s", Range::OpenClosed(0, 600), "median lag above this: clock behind, or far too late (bound: 600 s)"),
  };
  return t;
}

Status SensorMonitorParams::Validate() const {
  if (Status s = CheckRanges(SensorMonitorParamTable(), *this); !s) return s;
  if (!(silent_timeout_s >= timeout_s)) return Status::Error("silent_timeout_s: must be >= timeout_s");
  return Status::Ok();
}

Status LidarConsistencyParams::Validate() const { return CheckRanges(LidarConsistencyParamTable(), *this); }

Status StampSkewParams::Validate() const { return CheckRanges(StampSkewParamTable(), *this); }

}  // namespace roamer::supervision
