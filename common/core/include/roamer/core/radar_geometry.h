#pragma once
// The radar's beam geometry and range-Doppler bin mapping, written down once.
//
// A beam is 12 pixels: 3 elevation rows × 4 azimuth columns, each pixel 1° in azimuth and 2.5° in
// elevation (EchoDrive, ROAMER paper). Pixel index i = row * 4 + col, row 0 is the top row.
// Pixel centre: az = beam_az + (col − 1.5)·1°, el = beam_el + (1 − row)·2.5°.
// Bearing in the radar frame: u(az, el) = [cos el cos az, cos el sin az, sin el].
// Each pixel holds a range-Doppler map of n_range rows × n_doppler columns, float32 linear power,
// row-major, range bin r ↔ range r·range_res_m, Doppler bin k ↔ radial speed
// (k − n_doppler/2)·doppler_res_mps. Radial speed v_d = −uᵀ v_R (radar velocity in radar frame),
// so static targets ahead of a vehicle moving forward read negative.
#include <cstdint>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer {

struct RadarWaveform {
  int n_range = 256;               ///< range bins (rows)
  int n_doppler = 512;             ///< Doppler bins (columns)
  double range_res_m = 0.49;       ///< [m] per range bin
  double doppler_res_mps = 0.169;  ///< [m/s] per Doppler bin
  int pixel_rows = 3;
  int pixel_cols = 4;
  double pixel_width_rad = 1.0 * M_PI / 180.0;   ///< azimuth extent of a pixel
  double pixel_height_rad = 2.5 * M_PI / 180.0;  ///< elevation extent of a pixel

  int pixels() const { return pixel_rows * pixel_cols; }
  size_t cells_per_pixel() const { return static_cast<size_t>(n_range) * n_doppler; }
  size_t cells_per_beam() const { return cells_per_pixel() * pixels(); }
  double RangeOfBin(int r) const { return r * range_res_m; }
  double SpeedOfBin(double k) const { return (k - n_doppler / 2) * doppler_res_mps; }
  double BinOfSpeed(double v_mps) const { return v_mps / doppler_res_mps + n_doppler / 2; }
  double PixelAzimuth(double beam_az_rad, int pixel) const;
  double PixelElevation(double beam_el_rad, int pixel) const;
  Status Validate() const;
};

/// Unit bearing in the radar frame for azimuth/elevation [rad].
Vec3 RadarBearing(double azimuth_rad, double elevation_rad);

/// One beam: 12 range-Doppler maps and where they pointed.
struct RadarBeam {
  int64_t stamp_ns = 0;        ///< dwell centre on the host clock [ns]
  uint32_t seq = 0;
  double azimuth_rad = 0.0;    ///< beam centre azimuth, radar frame [rad]
  double elevation_rad = 0.0;  ///< beam centre elevation, radar frame [rad]
  int n_range = 0;
  int n_doppler = 0;
  int n_pixels = 0;
  /// power[(pixel * n_range + r) * n_doppler + k], float32 linear power.
  std::vector<float> power;

  const float* pixel(int i) const { return power.data() + static_cast<size_t>(i) * n_range * n_doppler; }
  float* pixel(int i) { return power.data() + static_cast<size_t>(i) * n_range * n_doppler; }
};

/// The azimuth sweep the radar runs: beams from az_min to az_max in steps, at one elevation.
struct RadarSweep {
  double az_min_rad = -40.0 * M_PI / 180.0;
  double az_max_rad = 40.0 * M_PI / 180.0;
  double az_step_rad = 4.0 * M_PI / 180.0;
  double elevation_rad = -2.5 * M_PI / 180.0;
  double beam_period_s = 0.0158;
  bool boustrophedon = true;   ///< sweep back and forth (true) or restart at az_min (false)
  /// Beam centre azimuth of the n-th beam.
  double AzimuthOfBeam(uint64_t n) const;
  int BeamsPerSweep() const;
  Status Validate() const;
};

}  // namespace roamer
