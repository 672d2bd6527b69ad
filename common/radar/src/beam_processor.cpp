#include "roamer/radar/beam_processor.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace roamer::radar {

namespace {

// Resolves a tie between bins a < b (both best) under `rule` (kAbstain handled by the caller).
int PreferBin(TieRule rule, int a, int b, int n_doppler) {
  switch (rule) {
    case TieRule::kHighestBin: return std::max(a, b);
    case TieRule::kLargestSpeed: {
      const int da = std::abs(a - n_doppler / 2), db = std::abs(b - n_doppler / 2);
      if (da != db) return da > db ? a : b;
      return std::min(a, b);  // symmetric about zero: prefer approaching (negative)
    }
    case TieRule::kLowestBin:
    case TieRule::kAbstain:
    default: return std::min(a, b);
  }
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
void CountColumns(const uint8_t* __restrict mask, int nd, const CellRect& e,
                  int* __restrict counts) {
  for (int r = e.r0; r < e.r1; ++r) {
    const uint8_t* row = mask + static_cast<size_t>(r) * nd;
    for (int k = e.k0; k < e.k1; ++k) counts[k] += row[k];
  }
}

}  // namespace

PixelDetail ChooseColumn(const ConsensusParams& p, const int* counts, int k0, int k1,
                         int n_doppler) {
  PixelDetail d;
  for (int k = k0; k < k1; ++k) {
    d.detections_in_envelope += counts[k];
    if (counts[k] > d.best_count) {
      d.best_count = counts[k];
      d.best_bin = k;
      d.tie = false;
    } else if (counts[k] == d.best_count && d.best_count > 0) {
      d.tie = true;
      d.best_bin = PreferBin(p.pixel_tie, d.best_bin, k, n_doppler);
    }
  }
  d.voted = d.best_bin >= 0 && d.best_count >= p.min_detections_per_pixel &&
            !(d.tie && p.pixel_tie == TieRule::kAbstain);
  return d;
}

void Consensus(const ConsensusParams& p, const RadarWaveform& wf,
               const std::vector<int>& pixel_bins, int pixels_with_detections,
               RadarVelocityMeasurement* m) {
  m->pixels_with_detections = static_cast<uint16_t>(pixels_with_detections);
  m->valid = false;
  m->doppler_bin = -1;
  m->votes = 0;
  if (pixels_with_detections == 0) {
    m->reason = RadarRejectReason::kNoDetections;
    return;
  }
  std::vector<int> voters;
  for (int b : pixel_bins)
    if (b >= 0) voters.push_back(b);
  // Candidates are the voters' own bins: the pooled mode is always one of them.
  int best_bin = -1, best_votes = 0;
  long best_sum = 0;
  bool real_tie = false;
  for (int c : voters) {
    int votes = 0;
    long sum = 0;
    for (int b : voters) {
      if (std::abs(b - c) <= p.pool_radius_bins) {
        ++votes;
        sum += b;
      }
    }
    if (votes > best_votes) {
      best_votes = votes;
      best_bin = c;
      best_sum = sum;
      real_tie = false;
    } else if (votes == best_votes && c != best_bin) {
      // Two candidates with the same supporters give the same speed: not a real tie.
      if (sum != best_sum) real_tie = true;
      const int keep = PreferBin(p.consensus_tie, best_bin, c, wf.n_doppler);
      if (keep == c) {
        best_bin = c;
        best_sum = sum;
      }
    }
  }
  m->doppler_bin = best_bin;
  m->votes = static_cast<uint16_t>(best_votes);
  if (static_cast<int>(voters.size()) < p.min_pixels) {
    m->reason = RadarRejectReason::kTooFewPixels;
    return;
  }
  if (best_votes < p.min_votes || (real_tie && p.consensus_tie == TieRule::kAbstain)) {
    m->reason = RadarRejectReason::kNoConsensus;
    return;
  }
  const double mean_bin = static_cast<double>(best_sum) / best_votes;
  m->radial_speed_mps = wf.SpeedOfBin(mean_bin);
  m->forward_speed_mps = -m->radial_speed_mps / std::cos(m->azimuth_rad);
  m->valid = true;
  m->reason = RadarRejectReason::kNone;
}

BeamProcessor::BeamProcessor(const RadarProcessorParams& params, const RadarWaveform& waveform)
    : params_(params), waveform_(waveform), cfar_(params.cfar) {
  envelope_ = params_.trim.Envelope(waveform_);
  if (params_.trim.cfar_envelope_only) {
    cfar_roi_ = envelope_;
  } else {
    cfar_roi_ = CellRect{0, waveform_.n_range, 0, waveform_.n_doppler};
  }
  mask_.assign(waveform_.cells_per_pixel(), 0);  // zero outside the roi, forever
  counts_.assign(waveform_.n_doppler, 0);
}

RadarVelocityMeasurement BeamProcessor::Process(const RadarBeam& beam, BeamDetails* details) {
  RadarVelocityMeasurement m;
  m.stamp_ns = beam.stamp_ns;
  m.seq = beam.seq;
  m.azimuth_rad = beam.azimuth_rad;
  m.elevation_rad = beam.elevation_rad;
  const int nr = waveform_.n_range, nd = waveform_.n_doppler, np = waveform_.pixels();
  if (beam.n_range != nr || beam.n_doppler != nd || beam.n_pixels != np ||
      beam.power.size() != waveform_.cells_per_beam()) {
    m.reason = RadarRejectReason::kMalformed;
    return m;
  }
  if (details) {
    details->envelope = envelope_;
    details->cfar_roi = cfar_roi_;
    details->detections.assign(waveform_.cells_per_beam(), 0);
    details->pixels.assign(np, PixelDetail{});
    details->column_counts.assign(static_cast<size_t>(np) * nd, 0);
  }
  const int notch = params_.trim.zero_doppler_notch_bins;
  std::vector<int> pixel_bins(np, -1);
  int pixels_with_detections = 0;
  for (int i = 0; i < np; ++i) {
    cfar_.Detect(beam.pixel(i), nr, nd, cfar_roi_, mask_.data());
    std::fill(counts_.begin(), counts_.end(), 0);
    CountColumns(mask_.data(), nd, envelope_, counts_.data());
    for (int k = std::max(0, nd / 2 - notch + 1); k < std::min(nd, nd / 2 + notch); ++k)
      counts_[k] = 0;
    const PixelDetail d =
        ChooseColumn(params_.consensus, counts_.data(), envelope_.k0, envelope_.k1, nd);
    if (d.detections_in_envelope > 0) ++pixels_with_detections;
    if (d.voted) pixel_bins[i] = d.best_bin;
    if (details) {
      details->pixels[i] = d;
      std::memcpy(details->detections.data() + static_cast<size_t>(i) * nr * nd, mask_.data(),
                  mask_.size());
      std::copy(counts_.begin(), counts_.end(),
                details->column_counts.begin() + static_cast<size_t>(i) * nd);
    }
  }
  Consensus(params_.consensus, waveform_, pixel_bins, pixels_with_detections, &m);
  if (details) details->consensus_bin = m.doppler_bin;
  return m;
}

}  // namespace roamer::radar
