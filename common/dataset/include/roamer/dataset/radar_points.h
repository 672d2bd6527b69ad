#pragma once
// radar_points.csv: the scans of a Doppler point-cloud radar, one detection per line, scans in
// time order (an imported recording's radar, or a simulated one exported for comparison):
//   t_ns,scan,x_m,y_m,z_m,radial_speed_mps,snr_db
// t_ns the scan's sample time (host epoch ns, integer); scan its sequence number (all lines of a
// scan share t_ns and scan); x, y, z in the radar frame [m]; radial speed = range rate
// (v_d = −uᵀ v_R for a static target) [m/s]; snr_db as the radar reports it (0 if none).
// Values print with 9 significant digits, which restores a float32 exactly. A scan with no
// detections is one line with empty point fields: `t_ns,scan,,,,,`.
#include <string>
#include <vector>

#include "roamer/core/radar_points.h"
#include "roamer/core/status.h"

namespace roamer::dataset {

const char* RadarPointsHeader();
/// Writes every scan; the error names the file.
Status WriteRadarPointsFile(const std::string& path, const std::vector<RadarPointCloud>& scans);
/// Reads strictly: wrong header, malformed or non-finite values, a scan number that goes back,
/// or two stamps for one scan are errors naming the line.
Result<std::vector<RadarPointCloud>> ReadRadarPointsFile(const std::string& path);

}  // namespace roamer::dataset
