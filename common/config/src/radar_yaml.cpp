#include "roamer/config/radar_yaml.h"
#include "roamer/service/service_params.h"

#include "roamer/config/param_table_yaml.h"

namespace roamer::config {

Status RadarDriverParams::Validate() const {
  if (auto s = processing.Validate(); !s) return s;
  return source.Validate();
}

radar::RadarProcessorParams LoadRadarProcessor(const ParamReader& radar) {
  radar::RadarProcessorParams p;
  LoadTable(radar, radar::RadarProcessorParamTable(), &p);
  ValidateOrFail(radar, p);
  return p;
}

radar::RadarSourceParams LoadRadarSource(const ParamReader& s, const std::string& base_dir) {
  radar::RadarSourceParams p;
  LoadTable(s, radar::RadarSourceParamTable(), &p);
  p.dataset_dir = ResolvePath(base_dir, p.dataset_dir);
  p.beam_file = ResolvePath(base_dir, p.beam_file);
  // The source's reasons start with "source." (its map); this reader is rooted there.
  if (Status st = p.Validate(); !st) {
    const std::string reason = st.reason.substr(std::string("source.").size());
    const size_t colon = reason.find(": ");
    s.Fail(reason.substr(0, colon), reason.substr(colon + 2));
  }
  return p;
}

radar::PointCloudEgoVelocityParams LoadPointCloudFrontEnd(const ParamReader& r) {
  radar::PointCloudEgoVelocityParams p;
  LoadTable(r, radar::PointCloudEgoVelocityParamTable(), &p);
  ValidateOrFail(r, p);
  return p;
}

radar::PointCloudEgoVelocityParams LoadPointCloudFrontEndFromDriverFile(const std::string& path) {
  const ParamReader radar = ParamReader::FromFile(path).Child("radar");
  if (!radar.Has("pointcloud")) return {};
  return LoadPointCloudFrontEnd(radar.Child("pointcloud"));
}

RadarDriverParams LoadRadarDriver(const ParamReader& r, const std::string& base_dir) {
  RadarDriverParams p;
  p.processing = LoadRadarProcessor(r.Child("radar"));
  if (r.Child("radar").Has("pointcloud")) p.pointcloud = LoadPointCloudFrontEnd(r.Child("radar").Child("pointcloud"));
  p.source = LoadRadarSource(r.Child("source"), base_dir);
  return p;
}

RadarDriverParams LoadRadarDriverFile(const std::string& path) {
  const ParamReader r = ParamReader::FromFile(path);
  RadarDriverParams p = LoadRadarDriver(r, DirOf(path));
  (void)service::LoadServiceParams(r);  // the skeleton's keys, so that Finish() checks the whole file
  r.Finish();
  return p;
}

}  // namespace roamer::config
