#include "roamer/config/radar_sim_yaml.h"

#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

namespace roamer::config {

namespace {

using sim::ObjectKindParams;
using sim::RadarSimParams;
using sim::RadarWindow;

// One list of (key, field) drives both loading and writing, so the two cannot drift apart.
struct Fields {
  std::vector<std::pair<std::string, bool*>> bools;
  std::vector<std::pair<std::string, double*>> doubles;
  std::vector<std::pair<std::string, int*>> ints;
  std::vector<std::pair<std::string, RadarWindow*>> windows;
};

void AddKind(Fields* f, const std::string& name, ObjectKindParams* k) {
  const std::string b = "objects." + name + ".";
  f->doubles.push_back({b + "density_per_m2", &k->density_per_m2});
  f->doubles.push_back({b + "rcs_median_dbsm", &k->rcs_median_dbsm});
  f->doubles.push_back({b + "rcs_sigma_db", &k->rcs_sigma_db});
  f->doubles.push_back({b + "height_m", &k->height_m});
  f->doubles.push_back({b + "radius_m", &k->radius_m});
  f->ints.push_back({b + "swerling", &k->swerling});
}

Fields FieldsOf(RadarSimParams* p) {
  Fields f;
  f.bools = {{"effects.noise", &p->noise_enabled},
             {"effects.clutter", &p->clutter_enabled},
             {"effects.speckle", &p->speckle_enabled},
             {"effects.objects", &p->objects_enabled},
             {"effects.movers", &p->movers_enabled},
             {"effects.window_sidelobes", &p->window_sidelobes_enabled},
             {"effects.antenna_sidelobes", &p->antenna_sidelobes_enabled},
             {"effects.leakage", &p->leakage_enabled},
             {"effects.interference", &p->interference_enabled}};
  f.doubles = {{"noise.floor_power", &p->noise_floor_power},
               {"noise.pixel_sigma_db", &p->noise_pixel_sigma_db},
               {"noise.temporal_amp_db", &p->noise_temporal_amp_db},
               {"noise.temporal_period_s", &p->noise_temporal_period_s},
               {"noise.range_tilt_db", &p->noise_range_tilt_db},
               {"clutter.snr_1m2_at_10m_db", &p->snr_1m2_at_10m_db},
               {"clutter.range_exponent", &p->range_exponent},
               {"clutter.gamma_db", &p->clutter_gamma_db},
               {"clutter.critical_grazing_deg", &p->clutter_critical_grazing_deg},
               {"clutter.ground_range_step_m", &p->ground_range_step_m},
               {"clutter.ground_azimuth_step_deg", &p->ground_azimuth_step_deg},
               {"clutter.ground_main_fan_half_deg", &p->ground_main_fan_half_deg},
               {"clutter.ground_far_azimuth_step_deg", &p->ground_far_azimuth_step_deg},
               {"clutter.ground_far_fan_half_deg", &p->ground_far_fan_half_deg},
               {"clutter.ground_min_range_m", &p->ground_min_range_m},
               {"clutter.min_contribution_rel_noise", &p->min_contribution_rel_noise},
               {"clutter.terrain_grid_step_m", &p->terrain_grid_step_m},
               {"antenna.beamwidth_scale", &p->antenna_beamwidth_scale},
               {"antenna.az_sidelobe_db", &p->antenna_az_sidelobe_db},
               {"antenna.el_sidelobe_db", &p->antenna_el_sidelobe_db},
               {"objects.corridor_m", &p->object_corridor_m},
               {"objects.trail_clear_half_width_m", &p->trail_clear_half_width_m},
               {"objects.post_spacing_m", &p->post_spacing_m},
               {"movers.per_minute", &p->movers_per_minute},
               {"movers.time_horizon_s", &p->mover_time_horizon_s},
               {"movers.speed_min_mps", &p->mover_speed_min_mps},
               {"movers.speed_max_mps", &p->mover_speed_max_mps},
               {"movers.rcs_median_dbsm", &p->mover_rcs_median_dbsm},
               {"movers.lifetime_s", &p->mover_lifetime_s},
               {"windows.range_sll_db", &p->range_window_sll_db},
               {"windows.doppler_sll_db", &p->doppler_window_sll_db},
               {"windows.sidelobe_apply_rel_noise", &p->sidelobe_apply_rel_noise},
               {"leakage.zero_range_db", &p->leakage_zero_range_db},
               {"leakage.range_decay_db_per_bin", &p->leakage_range_decay_db_per_bin},
               {"leakage.band_db", &p->leakage_band_db},
               {"leakage.doppler_skirt_bins", &p->leakage_doppler_skirt_bins},
               {"leakage.zero_doppler_ridge_db", &p->zero_doppler_ridge_db},
               {"leakage.zero_doppler_ridge_decay_db_per_bin", &p->zero_doppler_ridge_decay_db_per_bin},
               {"interference.probability", &p->interference_probability},
               {"interference.inr_min_db", &p->interference_inr_min_db},
               {"interference.inr_max_db", &p->interference_inr_max_db},
               {"interference.pixel_probability", &p->interference_pixel_probability}};
  f.ints = {{"windows.sidelobe_extent_bins", &p->sidelobe_extent_bins}};
  f.windows = {{"windows.range", &p->range_window}, {"windows.doppler", &p->doppler_window}};
  AddKind(&f, "rock", &p->rock);
  AddKind(&f, "bush", &p->bush);
  AddKind(&f, "tree", &p->tree);
  AddKind(&f, "post", &p->post);
  return f;
}

bool ParseWindow(const std::string& s, RadarWindow* w) {
  if (s == "hann") return *w = RadarWindow::kHann, true;
  if (s == "taylor") return *w = RadarWindow::kTaylor, true;
  return false;
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

RadarSimParams LoadRadarSim(const ParamReader& r) {
  RadarSimParams p;
  Fields f = FieldsOf(&p);
  for (auto& [k, v] : f.bools) r.GetOr(k, v);
  for (auto& [k, v] : f.doubles) r.GetOr(k, v);
  for (auto& [k, v] : f.ints) r.GetOr(k, v);
  for (auto& [k, v] : f.windows) {
    std::string name = sim::ToString(*v);
    r.GetOr(k, &name);
    if (!ParseWindow(name, v)) r.Fail(k, "expected hann or taylor, got '" + name + "'");
  }
  if (auto s = p.Validate(); !s) r.Fail("", s.reason);
  return p;
}

RadarSimParams LoadRadarSimFile(const std::string& path) {
  const ParamReader r = ParamReader::FromFile(path);
  RadarSimParams p = LoadRadarSim(r);
  r.Finish();
  return p;
}

RadarSimParams LoadRadarSimString(const std::string& yaml, const std::string& origin) {
  const ParamReader r = ParamReader::FromString(yaml, origin);
  RadarSimParams p = LoadRadarSim(r);
  r.Finish();
  return p;
}

std::string RadarSimToYaml(const RadarSimParams& in) {
  RadarSimParams p = in;
  Fields f = FieldsOf(&p);
  // Nested maps from dotted keys, in a stable (sorted) order.
  std::map<std::string, std::string> flat;
  for (auto& [k, v] : f.bools) flat[k] = *v ? "true" : "false";
  for (auto& [k, v] : f.doubles) flat[k] = Num(*v);
  for (auto& [k, v] : f.ints) flat[k] = std::to_string(*v);
  for (auto& [k, v] : f.windows) flat[k] = sim::ToString(*v);
  std::ostringstream os;
  std::vector<std::string> open;
  for (const auto& [key, value] : flat) {
    std::vector<std::string> parts;
    std::stringstream ss(key);
    for (std::string s; std::getline(ss, s, '.');) parts.push_back(s);
    size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (size_t i = common; i + 1 < parts.size(); ++i) {
      os << std::string(2 * i, ' ') << parts[i] << ":\n";
      open.push_back(parts[i]);
    }
    os << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << value << "\n";
  }
  return os.str();
}

}  // namespace roamer::config
