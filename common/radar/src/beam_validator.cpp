#include "roamer/radar/beam_validator.h"

#include <algorithm>
#include <cfloat>
#include <cstdint>
#include <cmath>

namespace roamer::radar {

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
int64_t FirstInvalidPower(const float* power, size_t n) {
  // On the IEEE-754 bit pattern: a float is a finite non-negative number iff its bits are below
  // 0x7F800000 (+Inf), or it is −0 (0x80000000). Integer compares vectorise where the float
  // compares with && did not. Blocks keep the common (all valid) case branch-free; the exact
  // index is searched only in a failing block.
  constexpr size_t kBlock = 4096;
  const uint32_t* bits = reinterpret_cast<const uint32_t*>(power);
  for (size_t b = 0; b < n; b += kBlock) {
    const size_t e = std::min(n, b + kBlock);
    uint32_t bad = 0;
    for (size_t i = b; i < e; ++i)
      bad |= static_cast<uint32_t>(bits[i] >= 0x7F800000u) &
             static_cast<uint32_t>(bits[i] != 0x80000000u);
    if (bad) {
      for (size_t i = b; i < e; ++i)
        if (!(power[i] >= 0.0f && power[i] <= FLT_MAX)) return static_cast<int64_t>(i);
    }
  }
  return -1;
}

ValidationResult BeamValidator::Check(const RadarBeam& beam) {
  ValidationResult v;
  auto reject = [&](RadarRejectReason r, std::string why) {
    v.reason = r;
    v.detail = std::move(why);
    ++counts_[static_cast<size_t>(r)];
    return v;
  };
  if (beam.n_range != waveform_.n_range || beam.n_doppler != waveform_.n_doppler ||
      beam.n_pixels != waveform_.pixels()) {
    return reject(RadarRejectReason::kMalformed,
                  "beam " + std::to_string(beam.seq) + ": dimensions " +
                      std::to_string(beam.n_pixels) + "x" + std::to_string(beam.n_range) + "x" +
                      std::to_string(beam.n_doppler) + ", waveform needs " +
                      std::to_string(waveform_.pixels()) + "x" +
                      std::to_string(waveform_.n_range) + "x" +
                      std::to_string(waveform_.n_doppler));
  }
  if (beam.power.size() != waveform_.cells_per_beam()) {
    return reject(RadarRejectReason::kMalformed,
                  "beam " + std::to_string(beam.seq) + ": " + std::to_string(beam.power.size()) +
                      " power values, expected " + std::to_string(waveform_.cells_per_beam()));
  }
  if (!std::isfinite(beam.azimuth_rad) || !std::isfinite(beam.elevation_rad) ||
      std::abs(beam.azimuth_rad) >= M_PI / 2 || std::abs(beam.elevation_rad) >= M_PI / 2) {
    return reject(RadarRejectReason::kMalformed,
                  "beam " + std::to_string(beam.seq) + ": azimuth/elevation not finite or "
                  "outside ±90°");
  }
  const int64_t bad = FirstInvalidPower(beam.power.data(), beam.power.size());
  if (bad >= 0) {
    const size_t cpp = waveform_.cells_per_pixel();
    const int pixel = static_cast<int>(bad / cpp);
    const int r = static_cast<int>((bad % cpp) / waveform_.n_doppler);
    const int k = static_cast<int>(bad % waveform_.n_doppler);
    return reject(RadarRejectReason::kMalformed,
                  "beam " + std::to_string(beam.seq) + ": pixel " + std::to_string(pixel) +
                      " cell (" + std::to_string(r) + ", " + std::to_string(k) + ") power " +
                      std::to_string(beam.power[bad]) + " is NaN, infinite or negative");
  }
  if (has_last_ && beam.stamp_ns <= last_stamp_ns_) {
    return reject(RadarRejectReason::kOutOfOrder,
                  "beam " + std::to_string(beam.seq) + ": stamp " +
                      std::to_string(beam.stamp_ns) + " ns not after previous " +
                      std::to_string(last_stamp_ns_) + " ns" +
                      (beam.stamp_ns == last_stamp_ns_ ? " (duplicate)" : ""));
  }
  has_last_ = true;
  last_stamp_ns_ = beam.stamp_ns;
  ++counts_[static_cast<size_t>(RadarRejectReason::kNone)];
  return v;
}

}  // namespace roamer::radar
