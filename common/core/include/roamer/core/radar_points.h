#pragma once
// A Doppler point-cloud radar scan (TI mmWave, Continental ARS, Oculii, Hugin, ...): detections
// with position and radial speed, as a point-cloud radar front-end (roamer/radar/
// pointcloud_ego_velocity.h) takes them. Sign convention as for the beams: the radial speed is
// the range rate, v_d = −uᵀ v_R for a static target (u the unit bearing from the radar, v_R the
// radar's velocity in its own frame), so static targets ahead read negative when driving forward.
#include <cstdint>
#include <vector>

#include "roamer/core/lie.h"

namespace roamer {

struct RadarDetection {
  Vec3 p_radar_m = Vec3::Zero();  ///< position in the radar frame [m]
  double radial_speed_mps = 0.0;  ///< range rate [m/s]
  double snr_db = 0.0;            ///< signal-to-noise ratio (or the driver's intensity) [dB]
};

struct RadarPointCloud {
  int64_t stamp_ns = 0;  ///< scan sample time [ns]
  uint32_t seq = 0;
  std::vector<RadarDetection> points;
};

}  // namespace roamer
