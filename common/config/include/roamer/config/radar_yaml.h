#pragma once
// config/radar_driver.yaml → the radar driver's Params: the DSP (radar.cfar, radar.trim,
// radar.consensus; roamer/radar/beam_processor.h) and the beam source (source.*;
// roamer/radar/source_params.h). The waveform and sweep come from the vehicle file.
#include <string>

#include "roamer/config/param_reader.h"
#include "roamer/radar/beam_processor.h"
#include "roamer/radar/pointcloud_ego_velocity.h"
#include "roamer/radar/source_params.h"

namespace roamer::config {

struct RadarDriverParams {
  radar::RadarProcessorParams processing;
  radar::RadarSourceParams source;
  /// radar.pointcloud (optional map): the point-cloud front-end (pointcloud_ego_velocity.h).
  radar::PointCloudEgoVelocityParams pointcloud;
  Status Validate() const;
};

/// Fills the DSP Params from a reader rooted at the `radar:` map (cfar, trim, consensus; all keys
/// required). Throws ConfigError naming file and key.
radar::RadarProcessorParams LoadRadarProcessor(const ParamReader& radar);
/// Fills the point-cloud front-end Params from a reader rooted at `radar.pointcloud` (every key
/// optional, in-class defaults otherwise). Throws ConfigError naming file and key.
radar::PointCloudEgoVelocityParams LoadPointCloudFrontEnd(const ParamReader& pointcloud);
/// The same from a driver file, defaults when it has no radar.pointcloud map.
radar::PointCloudEgoVelocityParams LoadPointCloudFrontEndFromDriverFile(const std::string& path);
/// Fills the source Params from a reader rooted at the `source:` map; relative paths are resolved
/// against `base_dir`.
radar::RadarSourceParams LoadRadarSource(const ParamReader& source, const std::string& base_dir);
/// Both, from a reader rooted at the driver file (does not Finish: the `service:` map is the
/// skeleton's).
RadarDriverParams LoadRadarDriver(const ParamReader& r, const std::string& base_dir);
/// Loads and Finish()es a whole driver file (reads and ignores nothing: `service:` is read too).
RadarDriverParams LoadRadarDriverFile(const std::string& path);

}  // namespace roamer::config
