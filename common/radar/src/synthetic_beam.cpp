#include "roamer/radar/synthetic_beam.h"

#include <cmath>
#include <random>

namespace roamer::radar {

void SynthesizeBeam(const RadarWaveform& wf, const SyntheticBeamSpec& spec, double azimuth_rad,
                    double elevation_rad, int64_t stamp_ns, uint32_t seq, uint64_t seed,
                    RadarBeam* out) {
  out->stamp_ns = stamp_ns;
  out->seq = seq;
  out->azimuth_rad = azimuth_rad;
  out->elevation_rad = elevation_rad;
  out->n_range = wf.n_range;
  out->n_doppler = wf.n_doppler;
  out->n_pixels = wf.pixels();
  out->power.resize(wf.cells_per_beam());
  std::mt19937_64 rng(seed);
  std::exponential_distribution<float> noise(static_cast<float>(1.0 / spec.noise_power));
  for (float& x : out->power) x = noise(rng);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::exponential_distribution<double> target(1.0 / (spec.noise_power * spec.target_snr));
  for (int i = 0; i < wf.pixels(); ++i) {
    float* map = out->pixel(i);
    const double az_c = wf.PixelAzimuth(azimuth_rad, i);
    const double el_c = wf.PixelElevation(elevation_rad, i);
    const int r_last = std::min(spec.last_target_range_bin, wf.n_range - 1);
    for (int r = std::max(0, spec.first_target_range_bin); r <= r_last; ++r) {
      if (u01(rng) >= spec.target_probability) continue;
      // A ground patch somewhere inside the pixel's footprint.
      const double az = az_c + (u01(rng) - 0.5) * wf.pixel_width_rad;
      const double el = el_c + (u01(rng) - 0.5) * wf.pixel_height_rad;
      const double v_d = -RadarBearing(az, el).dot(spec.v_radar_mps);
      const int k = static_cast<int>(std::lround(wf.BinOfSpeed(v_d)));
      if (k < 0 || k >= wf.n_doppler) continue;
      map[static_cast<size_t>(r) * wf.n_doppler + k] += static_cast<float>(target(rng));
    }
    std::uniform_int_distribution<int> rr(0, wf.n_range - 1), kk(0, wf.n_doppler - 1);
    for (int j = 0; j < spec.interferers; ++j)
      map[static_cast<size_t>(rr(rng)) * wf.n_doppler + kk(rng)] +=
          static_cast<float>(target(rng));
  }
}

}  // namespace roamer::radar
