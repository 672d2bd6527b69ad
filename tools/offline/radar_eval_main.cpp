// roamer_radar_eval: the radar figures of a radar pass against the simulator's truth.
//   beams, accepted (share of beams with a velocity while driving faster than 2 m/s),
//   accepted RMS error of the radial speed (truth: −uᵀ v_R at the beam centre bearing),
//   outlier rate (accepted beams more than 3 Doppler bins off).
//   roamer_radar_eval --dataset DIR --radar-log FILE [--json OUT] [--config config/radar_driver.yaml]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "beam_source.h"
#include "offline_inputs.h"
#include "roamer/cli/cli.h"
#include "roamer/config/radar_yaml.h"

using namespace roamer;

namespace {

struct Options {
  std::string dataset, log, json, config = std::string(ROAMER_DEFAULT_CONFIG_DIR) + "/radar_driver.yaml";
};

void AddOptions(CLI::App& app, Options* o) {
  app.add_option("--dataset", o->dataset, "dataset folder written by roamer_sim (the truth)")->required();
  app.add_option("--radar-log", o->log, "radar measurements (roamer_radar_offline --out)")->required();
  app.add_option("--json", o->json, "also write the figures to this JSON file");
  app.add_option("--config", o->config, "radar driver YAML")->capture_default_str();
}

/// JSON numbers cannot be NaN: a figure without data (no beam accepted) is written as null.
nlohmann::ordered_json Figure(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

int Run(const Options& o) {
  const std::string& log = o.log;
  const std::string& json = o.json;
  try {
    const auto radar = offline::ReadRadarLog(log);
    radar::RadarSourceParams sp;
    sp.kind = radar::BeamSourceKind::kSimulation;
    sp.dataset_dir = o.dataset;
    auto src = radar_driver::SimBeamSource::Open(sp);
    if (!src) throw std::runtime_error(src.reason);
    const double bin = (*src)->vehicle().radar_waveform.doppler_res_mps;
    size_t moving = 0, accepted_moving = 0, accepted = 0, outliers = 0;
    double se = 0.0, se_in = 0.0;
    for (const auto& r : radar) {
      const Vec3 v_R = (*src)->TruthRadarVelocity(r.seq);
      if (v_R.norm() > 2.0) {
        ++moving;
        accepted_moving += r.valid;
      }
      if (!r.valid) continue;
      ++accepted;
      const double truth = -RadarBearing(r.azimuth_rad, r.elevation_rad).dot(v_R);
      const double e = r.radial_speed_mps - truth;
      se += e * e;
      if (std::abs(e) > 3.0 * bin) ++outliers;
      else se_in += e * e;
    }
    const double rms = accepted ? std::sqrt(se / accepted) : NAN;
    const double rms_in = accepted > outliers ? std::sqrt(se_in / (accepted - outliers)) : NAN;
    const double share = moving ? static_cast<double>(accepted_moving) / moving : NAN;
    const double outlier_rate = accepted ? static_cast<double>(outliers) / accepted : NAN;
    std::printf("radar: %zu beams, %zu accepted; moving > 2 m/s: %zu beams, %.1f%% accepted; accepted RMS error %.3f m/s "
                "(%.3f m/s without the outliers); outliers (> 3 bins) %.2f%%\n", radar.size(), accepted, moving, 100 * share, rms,
                rms_in, 100 * outlier_rate);
    if (!json.empty()) {
      nlohmann::ordered_json j;
      j["beams"] = radar.size();
      j["accepted"] = accepted;
      j["moving_beams"] = moving;
      j["accepted_share_moving"] = Figure(share);
      j["accepted_rms_error_mps"] = Figure(rms);
      j["accepted_rms_error_inliers_mps"] = Figure(rms_in);
      j["outlier_rate"] = Figure(outlier_rate);
      std::ofstream out(json);
      out << j.dump(2) << "\n";
      if (!out) throw std::runtime_error(json + ": cannot write");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_radar_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Radar figures of a radar pass against the simulator's truth.", "roamer_radar_eval"};
  AddOptions(app, &o);
  if (auto code = cli::Parse(app, argc, argv, 1)) return *code;
  return Run(o);
}
