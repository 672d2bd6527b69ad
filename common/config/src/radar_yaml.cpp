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
  std::string kind;
  s.Get("kind", &kind);
  if (!radar::ParseBeamSourceKind(kind, &p.kind))
    s.Fail("kind", "expected simulation, beam_file or tcp, got '" + kind + "'");
  s.GetOr("rate_factor", &p.rate_factor);
  s.GetOr("start_offset_s", &p.start_offset_s);
  s.GetOr("start_at_unix_s", &p.start_at_unix_s);
  if (!(p.start_offset_s >= 0.0)) s.Fail("start_offset_s", "must be >= 0");
  if (!(p.start_at_unix_s >= 0.0)) s.Fail("start_at_unix_s", "must be >= 0");
  s.GetOr("dataset_dir", &p.dataset_dir);
  s.GetOr("beam_file", &p.beam_file);
  int64_t start = static_cast<int64_t>(p.start_beam), max = static_cast<int64_t>(p.max_beams);
  s.GetOr("start_beam", &start);
  s.GetOr("max_beams", &max);
  if (start < 0) s.Fail("start_beam", "must be >= 0");
  if (max < 0) s.Fail("max_beams", "must be >= 0");
  p.start_beam = static_cast<uint64_t>(start);
  p.max_beams = static_cast<uint64_t>(max);
  s.GetOr("stop_at_end", &p.stop_at_end);
  s.GetOr("restamp_to_now", &p.restamp_to_now);
  s.GetOr("tcp_bind_address", &p.tcp_bind_address);
  s.GetOr("tcp_port", &p.tcp_port);
  s.GetOr("tcp_idle_timeout_s", &p.tcp_idle_timeout_s);
  p.dataset_dir = ResolvePath(base_dir, p.dataset_dir);
  p.beam_file = ResolvePath(base_dir, p.beam_file);
  if (auto st = p.Validate(); !st) s.Fail("", st.reason);
  return p;
}

radar::PointCloudEgoVelocityParams LoadPointCloudFrontEnd(const ParamReader& r) {
  radar::PointCloudEgoVelocityParams p;
  r.GetOr("min_range_m", &p.min_range_m);
  r.GetOr("max_range_m", &p.max_range_m);
  r.GetOr("min_snr_db", &p.min_snr_db);
  r.GetOr("max_abs_radial_speed_mps", &p.max_abs_radial_speed_mps);
  r.GetOr("ransac_iterations", &p.ransac_iterations);
  r.GetOr("inlier_threshold_mps", &p.inlier_threshold_mps);
  r.GetOr("min_inliers", &p.min_inliers);
  r.GetOr("min_azimuth_spread_deg", &p.min_azimuth_spread_deg);
  r.GetOr("min_elevation_spread_deg", &p.min_elevation_spread_deg);
  r.GetOr("min_information_ratio", &p.min_information_ratio);
  r.GetOr("sigma_floor_mps", &p.sigma_floor_mps);
  r.GetOr("max_radial_per_scan", &p.max_radial_per_scan);
  int64_t seed = static_cast<int64_t>(p.seed);
  r.GetOr("seed", &seed);
  p.seed = static_cast<uint64_t>(seed);
  if (auto s = p.Validate(); !s) r.Fail("", s.reason);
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
