#pragma once
// roamer_offline's run: the fixed-lag smoother over a dataset's (or an input log's) events, its
// outputs written to a folder. The options are filled by CLI11 (AddOfflineOptions); main only
// parses them, runs an OfflineRun and reports its result. The events go through
// FixedLagSmoother::AddEvent, the dispatch the services use; this file only adds what a tool
// needs around it: files, the restart emulation and the run's figures.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "offline_inputs.h"
#include "roamer/core/status.h"

namespace roamer::offline {

struct OfflineOptions {
  InputOptions in;                 ///< dataset, radar source, dropout (filled from dropout_s)
  std::string out_dir;             ///< output folder (created)
  std::string mode;                ///< overrides smoother.mode when not empty
  std::string radar_factor;        ///< overrides smoother.radar_factor when not empty
  std::string config_dir = ROAMER_DEFAULT_CONFIG_DIR;  ///< folder of the service YAML files
  std::string record;              ///< input log to write ("" = none)
  std::string replay;              ///< input log to feed instead of the dataset ("" = dataset)
  std::vector<double> dropout_s;   ///< [start, end] of the LiDAR dropout [s], if given
  std::vector<std::pair<std::string, std::string>> sets;  ///< --set key=value, in order
  bool quiet = false;              ///< no progress lines
  double restart_at_s = -1.0;      ///< restart the smoother this long after the first IMU sample [s] (< 0: never)
  double restart_gap_s = 0.6;      ///< inputs lost across the restart [s]
  bool restart_no_prior = false;   ///< restart without the backed-up state
};

/// Registers every option of roamer_offline on `app`, writing into `o`.
void AddOfflineOptions(CLI::App& app, OfflineOptions* o);

/// What a finished run produced (the figures of run.json and the summary line).
struct OfflineSummary {
  std::string mode;               ///< the smoother's fusion mode
  size_t states = 0;              ///< IMU-rate states written to trajectory.tum
  double data_s = 0.0;            ///< first to last IMU sample [s]
  double wall_s = 0.0;            ///< wall time of the event loop [s]
  size_t solves = 0;
  double solve_ms_p50 = 0.0, solve_ms_p99 = 0.0, solve_ms_max = 0.0;  ///< [ms]
  std::string initialisation_status;  ///< the last smoother's, for a run without any state
};

class OfflineRun {
 public:
  explicit OfflineRun(OfflineOptions options) : o_(std::move(options)) {}

  /// Receives each progress line (without the "roamer_offline: " prefix); none when quiet.
  void SetProgress(std::function<void(const std::string&)> progress) { progress_ = std::move(progress); }

  /// Reads the configuration and the inputs, runs the smoother over them and writes the outputs
  /// (trajectory.tum, velocity.csv, smoothed.tum, solves.csv, run.json; the input log if asked).
  /// An error (bad options, configuration, input or output file) comes back with its reason; a
  /// run that produced no state is not an error here (summary.states == 0).
  Result<OfflineSummary> Run();

 private:
  void Progress(const char* format, ...) const;

  OfflineOptions o_;
  std::function<void(const std::string&)> progress_;
};

}  // namespace roamer::offline
