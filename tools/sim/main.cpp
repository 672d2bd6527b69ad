// roamer_sim: writes the dataset folder of one simulated drive, or prints its statistics.
//
//   roamer_sim --scenario config/scenarios/default.yaml --vehicle config/vehicle.yaml --seed 1
//     --out datasets/default_s1
//   roamer_sim --scenario config/scenarios/default.yaml --vehicle config/vehicle.yaml --stats-only
//
// Exit code 0 on success, 1 on a bad configuration or a write error, 2 on bad arguments.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "roamer/cli/cli.h"
#include "roamer/config/scenario_yaml.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/dataset/writer.h"
#include "roamer/sim/drive.h"

namespace {

struct Options {
  std::string scenario_file, vehicle_file, out_dir;
  uint64_t seed = 1;
  bool stats_only = false;
};

void AddOptions(CLI::App& app, Options* o) {
  app.add_option("--scenario", o->scenario_file, "scenario YAML (config/scenarios/)")->required();
  app.add_option("--vehicle", o->vehicle_file, "vehicle YAML (config/vehicle.yaml)")->required();
  app.add_option("--seed", o->seed, "random seed (non-negative integer)")->capture_default_str()->check(roamer::cli::kUnsigned);
  auto* out = app.add_option("--out", o->out_dir, "dataset folder to write");
  auto* stats = app.add_flag("--stats-only", o->stats_only, "print the drive's statistics, write nothing");
  out->excludes(stats);
}

void PrintStats(const roamer::sim::ScenarioParams& sc, uint64_t seed, const roamer::sim::DriveStats& s) {
  std::printf("scenario %s, seed %llu\n", sc.name.c_str(), static_cast<unsigned long long>(seed));
  std::printf("  distance        %.1f m\n", s.distance_m);
  std::printf("  top speed       %.2f m/s\n", s.top_speed_mps);
  std::printf("  duration        %.2f s\n", s.duration_s);
  std::printf("  at rest         %.1f %% of the time (|v| < 0.05 m/s)\n", 100.0 * s.rest_share);
  std::printf("  max lat accel   %.2f m/s^2\n", s.max_lat_accel_mps2);
  std::printf("  rms vert accel  %.2f m/s^2\n", s.rms_vert_accel_mps2);
  std::printf("  max |roll|      %.1f deg, max |pitch| %.1f deg\n", s.max_abs_roll_rad * 180 / M_PI,
              s.max_abs_pitch_rad * 180 / M_PI);
  std::printf("  height range    %.1f m (ride height %.3f .. %.3f m)\n", s.max_height_m - s.min_height_m,
              s.ride_height_min_m, s.ride_height_max_m);
  std::printf("  end to start    %.1f m\n", s.end_to_start_m);
}

int Run(const Options& o) {
  const std::string &scenario_file = o.scenario_file, &vehicle_file = o.vehicle_file, &out_dir = o.out_dir;
  const uint64_t seed = o.seed;
  const bool stats_only = o.stats_only;
  if (out_dir.empty() && !stats_only) {
    std::fprintf(stderr, "roamer_sim: give --out DIR or --stats-only (see --help)\n");
    return 2;
  }
  try {
    const roamer::sim::ScenarioParams sc = roamer::config::LoadScenarioFile(scenario_file);
    const roamer::VehicleParams vehicle = roamer::config::LoadVehicleFile(vehicle_file);
    if (stats_only) {
      const auto drive = roamer::sim::Drive::Build(sc, vehicle, seed);
      if (!drive) {
        std::fprintf(stderr, "roamer_sim: %s\n", drive.reason.c_str());
        return 1;
      }
      PrintStats(sc, seed, drive->Stats());
      return 0;
    }
    roamer::dataset::DatasetWriteOptions opt;
    opt.out_dir = out_dir;
    opt.scenario_file = scenario_file;
    opt.vehicle_file = vehicle_file;
    opt.seed = seed;
    const auto rep = roamer::dataset::WriteDataset(sc, vehicle, opt);
    if (!rep) {
      std::fprintf(stderr, "roamer_sim: %s\n", rep.reason.c_str());
      return 1;
    }
    PrintStats(sc, seed, rep->stats);
    std::printf("  wrote %s: %llu IMU samples (%llu CAN frames), %llu LiDAR poses (%llu outliers), "
                "radar scene %llu static + %llu moving\n",
                out_dir.c_str(), static_cast<unsigned long long>(rep->imu_samples),
                static_cast<unsigned long long>(rep->can_frames), static_cast<unsigned long long>(rep->lidar_samples),
                static_cast<unsigned long long>(rep->lidar_outliers),
                static_cast<unsigned long long>(rep->radar_static_reflectors),
                static_cast<unsigned long long>(rep->radar_moving_reflectors));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Writes the dataset folder of one simulated drive, or prints its statistics.", "roamer_sim"};
  AddOptions(app, &o);
  if (auto code = roamer::cli::Parse(app, argc, argv, 2)) return *code;
  return Run(o);
}
