#include <cmath>

#include "roamer/radar/beam_processor.h"

namespace roamer::radar {

const char* ToString(TieRule t) {
  switch (t) {
    case TieRule::kLowestBin: return "lowest_bin";
    case TieRule::kHighestBin: return "highest_bin";
    case TieRule::kLargestSpeed: return "largest_speed";
    case TieRule::kAbstain: return "abstain";
  }
  return "unknown";
}

bool ParseTieRule(const std::string& s, TieRule* out) {
  for (TieRule t : {TieRule::kLowestBin, TieRule::kHighestBin, TieRule::kLargestSpeed,
                    TieRule::kAbstain}) {
    if (s == ToString(t)) {
      *out = t;
      return true;
    }
  }
  return false;
}

Status TrimParams::Validate() const {
  if (!std::isfinite(min_range_m) || !std::isfinite(max_range_m) || min_range_m < 0.0 ||
      !(max_range_m > min_range_m))
    return Status::Error("trim: need 0 <= min_range_m < max_range_m");
  if (!std::isfinite(min_radial_speed_mps) || !std::isfinite(max_radial_speed_mps) ||
      !(max_radial_speed_mps > min_radial_speed_mps))
    return Status::Error("trim: need min_radial_speed_mps < max_radial_speed_mps");
  if (zero_doppler_notch_bins < 0 || zero_doppler_notch_bins > 64)
    return Status::Error("trim: zero_doppler_notch_bins must be in [0, 64]");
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
  if (min_detections_per_pixel < 1)
    return Status::Error("consensus.min_detections_per_pixel must be >= 1");
  if (pool_radius_bins < 0 || pool_radius_bins > 64)
    return Status::Error("consensus.pool_radius_bins must be in [0, 64]");
  if (min_votes < 1) return Status::Error("consensus.min_votes must be >= 1");
  if (min_pixels < 1) return Status::Error("consensus.min_pixels must be >= 1");
  if (min_votes > min_pixels)
    return Status::Error("consensus.min_votes must be <= min_pixels (votes come from voters)");
  return Status::Ok();
}

Status RadarProcessorParams::Validate() const {
  if (auto s = cfar.Validate(); !s) return s;
  if (auto s = trim.Validate(); !s) return s;
  return consensus.Validate();
}

}  // namespace roamer::radar
