#include "roamer/core/radar_geometry.h"

#include <cmath>
#include <string>

#include "roamer/core/measurements.h"

namespace roamer {

double RadarWaveform::PixelAzimuth(double beam_az_rad, int pixel) const {
  const int col = pixel % pixel_cols;
  return beam_az_rad + (col - 0.5 * (pixel_cols - 1)) * pixel_width_rad;
}

double RadarWaveform::PixelElevation(double beam_el_rad, int pixel) const {
  const int row = pixel / pixel_cols;
  return beam_el_rad + (0.5 * (pixel_rows - 1) - row) * pixel_height_rad;
}

Status RadarWaveform::Validate() const {
  if (n_range <= 0 || n_doppler <= 0 || n_doppler % 2 != 0)
    return Status::Error("n_range must be > 0 and n_doppler even and > 0");
  if (!(range_res_m > 0.0) || !(doppler_res_mps > 0.0))
    return Status::Error("range_res_m and doppler_res_mps must be > 0");
  if (pixel_rows <= 0 || pixel_cols <= 0) return Status::Error("pixel_rows/cols must be > 0");
  if (!(pixel_width_rad > 0.0) || !(pixel_height_rad > 0.0))
    return Status::Error("pixel extents must be > 0");
  return Status::Ok();
}

Vec3 RadarBearing(double az, double el) {
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

int RadarSweep::BeamsPerSweep() const {
  return static_cast<int>(std::floor((az_max_rad - az_min_rad) / az_step_rad + 1e-9)) + 1;
}

double RadarSweep::AzimuthOfBeam(uint64_t n) const {
  const int m = BeamsPerSweep();
  if (m <= 1) return az_min_rad;
  uint64_t idx;
  if (boustrophedon) {
    const uint64_t period = 2 * static_cast<uint64_t>(m) - 2;
    const uint64_t k = n % period;
    idx = k < static_cast<uint64_t>(m) ? k : period - k;
  } else {
    idx = n % static_cast<uint64_t>(m);
  }
  return az_min_rad + static_cast<double>(idx) * az_step_rad;
}

Status RadarSweep::Validate() const {
  if (!(az_max_rad >= az_min_rad)) return Status::Error("az_max must be >= az_min");
  if (!(az_step_rad > 0.0)) return Status::Error("az_step must be > 0");
  if (!(beam_period_s > 0.0)) return Status::Error("beam_period_s must be > 0");
  if (std::abs(az_min_rad) >= M_PI / 2 || std::abs(az_max_rad) >= M_PI / 2)
    return Status::Error("azimuth must stay within ±90° (forward speed divides by cos az)");
  return Status::Ok();
}

const char* ToString(RadarRejectReason r) {
  switch (r) {
    case RadarRejectReason::kNone: return "accepted";
    case RadarRejectReason::kMalformed: return "malformed";
    case RadarRejectReason::kOutOfOrder: return "out_of_order";
    case RadarRejectReason::kTooFewPixels: return "too_few_pixels";
    case RadarRejectReason::kNoConsensus: return "no_consensus";
    case RadarRejectReason::kNoDetections: return "no_detections";
  }
  return "unknown";
}

}  // namespace roamer
