#include "roamer/config/calibration_error_yaml.h"

namespace roamer::config {

void LoadCalibrationError(const ParamReader& r, sim::CalibrationError* out) {
  const std::string k = "calibration_error.";
  r.GetOr(k + "radar_rpy_deg", &out->radar_rpy_deg);
  r.GetOr(k + "radar_time_offset_s", &out->radar_time_offset_s);
  r.GetOr(k + "radar_time_drift_s_per_s", &out->radar_time_drift_s_per_s);
  r.GetOr(k + "lidar_time_offset_s", &out->lidar_time_offset_s);
  r.GetOr(k + "lidar_time_drift_s_per_s", &out->lidar_time_drift_s_per_s);
  if (Status s = out->Validate(); !s) {
    // The reason starts with the full key ("calibration_error.radar_time_offset_s: ...").
    const size_t colon = s.reason.find(':');
    r.Fail(s.reason.substr(0, colon), colon == std::string::npos ? s.reason : s.reason.substr(colon + 2));
  }
}

}  // namespace roamer::config
