#pragma once
// A simple, self-contained test-signal generator for the radar DSP: exponential (square-law
// Gaussian) noise plus static ground returns whose Doppler follows v_d = −uᵀ v_R over each
// pixel's angular extent. It is NOT the simulator (roamer_sim models terrain, RCS and the
// radar equation); it exists so DSP tests and benchmarks do not depend on the simulator.
#include <cstdint>

#include "roamer/core/lie.h"
#include "roamer/core/radar_geometry.h"

namespace roamer::radar {

struct SyntheticBeamSpec {
  Vec3 v_radar_mps = Vec3(10.0, 0.0, 0.0);  ///< radar velocity in radar frame [m/s]
  double noise_power = 1.0;                 ///< mean noise power (linear)
  double target_snr = 20.0;                 ///< mean target power / noise power (linear)
  double target_probability = 0.3;          ///< chance that a range bin holds a ground return
  int first_target_range_bin = 10;          ///< ground returns from this range bin …
  int last_target_range_bin = 150;          ///< … to this one (inclusive)
  int interferers = 0;                      ///< random bright cells per pixel (outliers)
};

/// Fills `out` (dimensions of `wf`) deterministically from `seed`.
void SynthesizeBeam(const RadarWaveform& wf, const SyntheticBeamSpec& spec, double azimuth_rad,
                    double elevation_rad, int64_t stamp_ns, uint32_t seq, uint64_t seed,
                    RadarBeam* out);

}  // namespace roamer::radar
