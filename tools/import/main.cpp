// roamer_import: a ROS 1 bag (v2.0) or a ROS 2 MCAP bag → a dataset folder that roamer_offline,
// roamer_eval and the radar tools read unchanged.
//   roamer_import --bag FILE --map MAP.yaml --out DIR [--quiet]
// The mapping file is described in config/import/README.md. Prints a JSON summary on stdout and a
// progress line on stderr.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "importer.h"

int main(int argc, char** argv) {
  roamer::import::ImportOptions o;
  bool quiet = false;
  o.default_vehicle = std::string(ROAMER_DEFAULT_CONFIG_DIR) + "/vehicle.yaml";
  CLI::App app{"Import a ROS 1 bag or ROS 2 MCAP bag as a ROAMER dataset"};
  app.add_option("--bag", o.bag_file, "ROS 1 .bag (v2.0) or ROS 2 .mcap")->required()->check(CLI::ExistingFile);
  app.add_option("--map", o.map_file, "mapping file (config/import/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o.out_dir, "dataset folder to write")->required();
  app.add_option("--vehicle", o.default_vehicle, "base vehicle file when the map names none");
  app.add_flag("--quiet", quiet, "no progress line");
  CLI11_PARSE(app, argc, argv);
  // On a terminal one line rewritten in place; into a log one line per 20 %.
  const bool tty = isatty(STDERR_FILENO) != 0;
  if (!quiet)
    o.progress = [tty](uint64_t done, uint64_t total) {
      const double pct = 100.0 * static_cast<double>(done) / static_cast<double>(total);
      if (!tty && static_cast<uint64_t>(pct + 0.5) % 20 != 0) return;
      std::fprintf(stderr, "%sroamer_import: %3.0f %% (%llu of %llu messages)%s", tty ? "\r" : "", pct,
                   static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), tty ? "" : "\n");
    };
  const auto r = roamer::import::RunImport(o);
  if (!quiet && tty) std::fprintf(stderr, "\n");
  if (!r) {
    std::fprintf(stderr, "roamer_import: %s\n", r.reason.c_str());
    return 1;
  }
  nlohmann::json j = {{"out", o.out_dir},
                      {"format", r->format},
                      {"duration_s", r->duration_s},
                      {"imu", r->imu},
                      {"imu_dropped", r->imu_dropped},
                      {"lidar_odometry", r->lidar},
                      {"radar_scans", r->radar_scans},
                      {"radar_points", r->radar_points},
                      {"radar_points_dropped_non_finite", r->radar_points_dropped},
                      {"truth_poses", r->truth_poses},
                      {"truth_twists", r->truth_twists},
                      {"truth_twists_unmatched", r->truth_twists_unmatched}};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
