#pragma once
// Gate in front of the BeamProcessor: a beam with the wrong dimensions, a NaN/Inf or negative
// power, or a stamp not strictly after the last accepted beam's is rejected and counted, never
// processed (and never crashes). Malformed beams do not advance the stamp.
#include <array>
#include <cstdint>
#include <string>

#include "roamer/core/measurements.h"
#include "roamer/core/radar_geometry.h"

namespace roamer::radar {

struct ValidationResult {
  RadarRejectReason reason = RadarRejectReason::kNone;  ///< kNone, kMalformed or kOutOfOrder
  std::string detail;                                    ///< human-readable why
  bool ok() const { return reason == RadarRejectReason::kNone; }
};

class BeamValidator {
 public:
  explicit BeamValidator(const RadarWaveform& waveform) : waveform_(waveform) {}

  /// Checks a beam and, if it passes, remembers its stamp.
  ValidationResult Check(const RadarBeam& beam);
  /// Rejections so far for a reason (kNone counts accepted beams).
  uint64_t count(RadarRejectReason r) const { return counts_[static_cast<size_t>(r)]; }
  /// Records a rejection that happened before a beam existed (e.g. an undecodable record).
  void CountExternal(RadarRejectReason r) { ++counts_[static_cast<size_t>(r)]; }
  void Reset() { has_last_ = false; }

 private:
  RadarWaveform waveform_;
  bool has_last_ = false;
  int64_t last_stamp_ns_ = 0;
  std::array<uint64_t, 8> counts_{};
};

/// Index of the first cell that is NaN, ±Inf or negative, or -1 if all are valid.
int64_t FirstInvalidPower(const float* power, size_t n);

}  // namespace roamer::radar
