#pragma once
// One radar beam (12 range-Doppler maps) → one radial-speed measurement (ROAMER paper,
// "Doppler Estimate from Radar Beam"):
//   1. trim each map to the configured range and radial-speed envelope (TrimParams);
//   2. CA-CFAR (cfar.h) on the envelope plus the window margin only — the reference cells outside
//      the envelope are still read, so every detection inside the envelope is the one a full-map
//      CFAR would give (or on the whole map if trim.cfar_envelope_only is false, e.g. to render);
//   3. per pixel: the Doppler column inside the envelope (outside the optional zero-Doppler notch) with the most detections (tie rule
//      configurable); a pixel with fewer than min_detections_per_pixel detections in that column
//      abstains;
//   4. consensus: the mode of the voting pixels' bins, where a pixel bin b_i supports candidate
//      b if |b_i − b| ≤ pool_radius_bins (0 = exact mode). Accepted only if the mode has at least
//      min_votes supporters and at least min_pixels pixels voted. The reported speed is the mean
//      of the supporting pixels' bins mapped to speed (with pooling this refines below one bin;
//      without pooling it is exactly the mode's bin).
// The result is the radial speed along the beam centre (azimuth, elevation), in the radar frame R
// (x boresight, y left, z up). Sign: v_d = −uᵀ v_R, so static targets ahead of a vehicle moving
// forward read negative. Doppler bin k ↔ v_d = (k − n_doppler/2)·doppler_res (radar_geometry.h).
// Forward speed: −v_d / cos(azimuth) (elevation neglected, as in the paper's beam model).
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/core/measurements.h"
#include "roamer/core/radar_geometry.h"
#include "roamer/core/status.h"
#include "roamer/radar/cfar.h"

namespace roamer::radar {

/// How to choose among equally good Doppler bins (per pixel, and among consensus candidates).
enum class TieRule : uint8_t {
  kLowestBin = 0,     ///< most negative radial speed
  kHighestBin = 1,    ///< most positive radial speed
  kLargestSpeed = 2,  ///< farthest from zero Doppler (the "left-most edge of the smear" when
                      ///< driving forward: the direction closest to the velocity vector)
  kAbstain = 3,       ///< a pixel abstains / the beam is rejected (kNoConsensus)
};
const char* ToString(TieRule t);
bool ParseTieRule(const std::string& s, TieRule* out);

struct TrimParams {
  double min_range_m = 1.5;              ///< nearest range used for voting [m]
  double max_range_m = 100.0;            ///< farthest range used for voting [m]
  double min_radial_speed_mps = -20.0;   ///< lowest radial speed used for voting [m/s]
  double max_radial_speed_mps = 5.0;     ///< highest radial speed used for voting [m/s]
  /// Doppler columns with |k − n_doppler/2| < this do not vote (0 = no notch, 1 = the zero bin,
  /// 2 = zero ± 1 …): rejects the zero-Doppler leakage ridge, at the cost of not measuring
  /// speeds inside the notch (a standing vehicle then gives kNoDetections/kTooFewPixels).
  int zero_doppler_notch_bins = 3;
  bool cfar_envelope_only = true;        ///< run CFAR only on the envelope (+ window margin)
  Status Validate() const;
  /// The envelope as a cell rectangle of `wf` (may be empty if it misses the map entirely).
  CellRect Envelope(const RadarWaveform& wf) const;
};

struct ConsensusParams {
  int min_detections_per_pixel = 3;     ///< a pixel whose best column has fewer abstains
  TieRule pixel_tie = TieRule::kLargestSpeed;      ///< tie between columns of one pixel
  int pool_radius_bins = 1;             ///< bins within ±this support a candidate (0 = exact mode)
  int min_votes = 6;                    ///< supporters the mode needs to accept the beam
  int min_pixels = 6;                   ///< voting (non-abstaining) pixels the beam needs
  TieRule consensus_tie = TieRule::kAbstain;       ///< tie between consensus candidates
  Status Validate() const;
};

struct RadarProcessorParams {
  CfarParams cfar;
  TrimParams trim;
  ConsensusParams consensus;
  Status Validate() const;
};

/// Every parameter (key, member, unit, range, doc), keys relative to their map: `trim:`,
/// `consensus:`, and for the whole processor `cfar.*`, `trim.*`, `consensus.*` (the `radar:` map).
const ParamTable<TrimParams>& TrimParamTable();
const ParamTable<ConsensusParams>& ConsensusParamTable();
const ParamTable<RadarProcessorParams>& RadarProcessorParamTable();

/// What one pixel contributed (for the render tool and tests).
struct PixelDetail {
  int detections_in_envelope = 0;  ///< CFAR detections inside the envelope
  int best_bin = -1;               ///< Doppler bin with the most detections (-1: none)
  int best_count = 0;              ///< detections in that column
  bool tie = false;                ///< several columns had best_count
  bool voted = false;              ///< best_count ≥ min_detections_per_pixel and tie resolved
};

/// Per-beam intermediate results, filled when requested.
struct BeamDetails {
  CellRect envelope;                 ///< voting envelope (cells)
  CellRect cfar_roi;                 ///< cells CFAR was run on
  std::vector<uint8_t> detections;   ///< n_pixels × n_range × n_doppler, 1 = H1 (0 outside roi)
  std::vector<PixelDetail> pixels;   ///< per pixel
  std::vector<int> column_counts;    ///< n_pixels × n_doppler detections per column (envelope)
  int consensus_bin = -1;            ///< chosen candidate bin (-1: none)
};

/// Turns beams into radial speeds. Holds scratch buffers: one instance per thread.
class BeamProcessor {
 public:
  /// `params` must Validate(); `waveform` gives the map size and bin mapping.
  BeamProcessor(const RadarProcessorParams& params, const RadarWaveform& waveform);

  /// Processes one beam whose dimensions match the waveform (else reason kMalformed). Finite,
  /// non-negative power is the BeamValidator's job; this function never reads out of bounds.
  RadarVelocityMeasurement Process(const RadarBeam& beam, BeamDetails* details = nullptr);

  const RadarProcessorParams& params() const { return params_; }
  const RadarWaveform& waveform() const { return waveform_; }
  const CellRect& envelope() const { return envelope_; }

 private:
  RadarProcessorParams params_;
  RadarWaveform waveform_;
  CellRect envelope_;
  CellRect cfar_roi_;
  CaCfar cfar_;
  std::vector<uint8_t> mask_;    ///< one pixel's detections (zero outside the roi)
  std::vector<int> counts_;      ///< one pixel's column counts
};

/// Consensus over the per-pixel choices (exposed for tests): fills m's bin, votes, reason.
/// `pixel_bins[i]` is -1 for a pixel that did not vote.
void Consensus(const ConsensusParams& p, const RadarWaveform& wf, const std::vector<int>& pixel_bins,
               int pixels_with_detections, RadarVelocityMeasurement* m);

/// Per-pixel column choice (exposed for tests) over counts[k0, k1).
PixelDetail ChooseColumn(const ConsensusParams& p, const int* counts, int k0, int k1,
                         int n_doppler);

}  // namespace roamer::radar

namespace roamer {
template <>
struct EnumNames<radar::TieRule> {
  static constexpr std::pair<radar::TieRule, const char*> kValues[] = {
      {radar::TieRule::kLowestBin, "lowest_bin"}, {radar::TieRule::kHighestBin, "highest_bin"},
      {radar::TieRule::kLargestSpeed, "largest_speed"}, {radar::TieRule::kAbstain, "abstain"}};
};
}  // namespace roamer
