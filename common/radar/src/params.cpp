#include <cmath>

#include "roamer/radar/beam_processor.h"

namespace roamer::radar {

const char* ToString(TieRule t) { return EnumName(t); }

bool ParseTieRule(const std::string& s, TieRule* out) { return EnumFromName(s, out); }

const ParamTable<TrimParams>& TrimParamTable() {
  using P = TrimParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, min_range_m, "min_range_m", "m", Range::Closed(0, 10000), "nearest range used for voting"),
      ROAMER_PARAM_REQUIRED(P, max_range_m, "max_range_m", "m", Range::OpenClosed(0, 10000), "farthest range used for voting (> min_range_m)"),
      ROAMER_PARAM_REQUIRED(P, min_radial_speed_mps, "min_radial_speed_mps", "m/s", Range::Closed(-300, 300), "lowest radial speed used for voting"),
      ROAMER_PARAM_REQUIRED(P, max_radial_speed_mps, "max_radial_speed_mps", "m/s", Range::Closed(-300, 300), "highest radial speed used for voting (> min)"),
      ROAMER_PARAM_REQUIRED(P, zero_doppler_notch_bins, "zero_doppler_notch_bins", "bins", Range::Closed(0, 64), "Doppler columns this close to zero do not vote (0: no notch)"),
      ROAMER_PARAM_REQUIRED(P, cfar_envelope_only, "cfar_envelope_only", "", Range::Any(), "run CFAR only on the envelope (+ window margin)"),
  };
  return t;
}

const ParamTable<ConsensusParams>& ConsensusParamTable() {
  using P = ConsensusParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, min_detections_per_pixel, "min_detections_per_pixel", "", Range::Closed(1, 1e6), "a pixel whose best column has fewer abstains"),
      ROAMER_PARAM_REQUIRED(P, pixel_tie, "pixel_tie", "", Range::Any(), "tie between columns of one pixel"),
      ROAMER_PARAM_REQUIRED(P, pool_radius_bins, "pool_radius_bins", "bins", Range::Closed(0, 64), "bins within +-this support a candidate (0: exact mode)"),
      ROAMER_PARAM_REQUIRED(P, min_votes, "min_votes", "", Range::Closed(1, 1e6), "supporters the mode needs to accept the beam (<= min_pixels)"),
      ROAMER_PARAM_REQUIRED(P, min_pixels, "min_pixels", "", Range::Closed(1, 1e6), "voting (non-abstaining) pixels the beam needs"),
      ROAMER_PARAM_REQUIRED(P, consensus_tie, "consensus_tie", "", Range::Any(), "tie between consensus candidates"),
  };
  return t;
}

const ParamTable<RadarProcessorParams>& RadarProcessorParamTable() {
  using P = RadarProcessorParams;
  static const ParamTable<P> t = [] {
    ParamTable<P> rows;
    AppendNested(&rows, CfarParamTable(), "cfar.", "cfar.", [](P& p) -> CfarParams& { return p.cfar; });
    AppendNested(&rows, TrimParamTable(), "trim.", "trim.", [](P& p) -> TrimParams& { return p.trim; });
    AppendNested(&rows, ConsensusParamTable(), "consensus.", "consensus.", [](P& p) -> ConsensusParams& { return p.consensus; });
    return rows;
  }();
  return t;
}

Status TrimParams::Validate() const {
  if (Status s = CheckRanges(TrimParamTable(), *this); !s) return s;
  if (!(max_range_m > min_range_m)) return Status::Error("max_range_m: must be > min_range_m");
  if (!(max_radial_speed_mps > min_radial_speed_mps))
    return Status::Error("max_radial_speed_mps: must be > min_radial_speed_mps");
  return Status::Ok();
}

CellRect TrimParams::Envelope(const RadarWaveform& wf) const {
  // Bins whose centre value lies inside the closed intervals; 1e-9 absorbs the rounding of
  // speeds given as exact multiples of the resolution.
  CellRect e;
  e.r0 = std::max(0, static_cast<int>(std::ceil(min_range_m / wf.range_res_m - 1e-9)));
  e.r1 = std::min(wf.n_range, static_cast<int>(std::floor(max_range_m / wf.range_res_m + 1e-9)) + 1);
  e.k0 = std::max(0, static_cast<int>(std::ceil(wf.BinOfSpeed(min_radial_speed_mps) - 1e-9)));
  e.k1 = std::min(wf.n_doppler,
                  static_cast<int>(std::floor(wf.BinOfSpeed(max_radial_speed_mps) + 1e-9)) + 1);
  if (e.r1 < e.r0) e.r1 = e.r0;
  if (e.k1 < e.k0) e.k1 = e.k0;
  return e;
}

Status ConsensusParams::Validate() const {
  if (Status s = CheckRanges(ConsensusParamTable(), *this); !s) return s;
  if (min_votes > min_pixels) return Status::Error("min_votes: must be <= min_pixels (votes come from voters)");
  return Status::Ok();
}

Status RadarProcessorParams::Validate() const {
  if (auto s = cfar.Validate(); !s) return Status::Error("cfar." + s.reason);
  if (auto s = trim.Validate(); !s) return Status::Error("trim." + s.reason);
  if (auto s = consensus.Validate(); !s) return Status::Error("consensus." + s.reason);
  return Status::Ok();
}

}  // namespace roamer::radar
