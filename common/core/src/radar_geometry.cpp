#include "roamer/core/radar_geometry.h"

#include "roamer/core/vehicle_params.h"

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

const ParamTable<RadarWaveform>& RadarWaveformParamTable() {
  using P = RadarWaveform;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, n_range, "n_range", "bins", Range::Closed(1, 65536), "range bins (rows) of a range-Doppler map"),
      ROAMER_PARAM_REQUIRED(P, n_doppler, "n_doppler", "bins", Range::Closed(2, 65536), "Doppler bins (columns; even)"),
      ROAMER_PARAM_REQUIRED(P, range_res_m, "range_res_m", "m", Range::OpenClosed(0, 100), "range per bin"),
      ROAMER_PARAM_REQUIRED(P, doppler_res_mps, "doppler_res_mps", "m/s", Range::OpenClosed(0, 100), "radial speed per Doppler bin"),
      ROAMER_PARAM_REQUIRED(P, pixel_rows, "pixel_rows", "", Range::Closed(1, 64), "pixel rows of a beam (elevation)"),
      ROAMER_PARAM_REQUIRED(P, pixel_cols, "pixel_cols", "", Range::Closed(1, 64), "pixel columns of a beam (azimuth)"),
      Required(ROAMER_PARAM_CODEC(P, pixel_width_rad, "pixel_width_deg", "deg", "azimuth extent of a pixel (> 0)", DegreesCodec)),
      Required(ROAMER_PARAM_CODEC(P, pixel_height_rad, "pixel_height_deg", "deg", "elevation extent of a pixel (> 0)", DegreesCodec)),
  };
  return t;
}

const ParamTable<RadarSweep>& RadarSweepParamTable() {
  using P = RadarSweep;
  static const ParamTable<P> t = {
      Required(ROAMER_PARAM_CODEC(P, az_min_rad, "az_min_deg", "deg", "first beam azimuth (|az| < 90: forward speed divides by cos az)", DegreesCodec)),
      Required(ROAMER_PARAM_CODEC(P, az_max_rad, "az_max_deg", "deg", "last beam azimuth (>= az_min_deg, |az| < 90)", DegreesCodec)),
      Required(ROAMER_PARAM_CODEC(P, az_step_rad, "az_step_deg", "deg", "azimuth step between beams (> 0)", DegreesCodec)),
      Required(ROAMER_PARAM_CODEC(P, elevation_rad, "elevation_deg", "deg", "beam elevation", DegreesCodec)),
      ROAMER_PARAM_REQUIRED(P, beam_period_s, "beam_period_s", "s", Range::OpenClosed(0, 10), "time between beams"),
      ROAMER_PARAM_REQUIRED(P, boustrophedon, "boustrophedon", "", Range::Any(), "sweep back and forth (true) or restart at az_min (false)"),
  };
  return t;
}

Status RadarWaveform::Validate() const {
  if (Status s = CheckRanges(RadarWaveformParamTable(), *this); !s) return s;
  if (n_doppler % 2 != 0) return Status::Error("n_doppler: must be even");
  if (!(pixel_width_rad > 0.0)) return Status::Error("pixel_width_deg: must be > 0");
  if (!(pixel_height_rad > 0.0)) return Status::Error("pixel_height_deg: must be > 0");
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
  if (Status s = CheckRanges(RadarSweepParamTable(), *this); !s) return s;
  if (!(az_max_rad >= az_min_rad)) return Status::Error("az_max_deg: must be >= az_min_deg");
  if (!(az_step_rad > 0.0)) return Status::Error("az_step_deg: must be > 0");
  if (std::abs(az_min_rad) >= M_PI / 2 || std::abs(az_max_rad) >= M_PI / 2)
    return Status::Error("az_min_deg: azimuths must stay within +-90 deg (forward speed divides by cos az)");
  if (!std::isfinite(elevation_rad) || std::abs(elevation_rad) >= M_PI / 2)
    return Status::Error("elevation_deg: must be within +-90 deg");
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
