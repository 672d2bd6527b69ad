// roamer_offline: runs the fixed-lag smoother on a simulated dataset without DDS, through the same
// cores as the services (see offline_inputs.h), and writes the estimate.
//
//   roamer_offline --dataset DIR --out DIR [--mode LI|RI|LRI] [--radar-factor forward|radial]
//                  [--dropout START END] [--radar-log FILE] [--config-dir config]
//                  [--set smoother.key=value ...] [--record-inputs FILE] [--replay-inputs FILE]
//                  [--restart-at T_S [--restart-gap G_S] [--restart-no-prior]]
//                  [--radar-source auto|beams|pointcloud]
//
// --radar-source pointcloud runs the Doppler point-cloud front-end (RANSAC ego-velocity, its
// inliers' radial speeds into the radial-speed factor) on radar_points.csv of an imported dataset
// (roamer_import), or on scans rendered from a simulated dataset's scene; auto picks pointcloud
// for imported datasets and the EchoDrive beams otherwise.
//
// Writes DIR/trajectory.tum (T_world_imu at IMU rate), DIR/smoothed.tum (the newest node after
// each solve), DIR/velocity.csv (world and body
// velocities, biases, mode), DIR/solves.csv (per solve: iterations, convergence, nodes, cost, time) and
// DIR/run.json (counters, solve-time percentiles, real-time factor).
// --replay-inputs feeds an input log recorded by the smoother service (node.record_inputs) instead
// of the dataset: the same inputs in the same order give the same estimate as the service.
// --restart-at emulates a smoother killed at speed and restarted without DDS: at T_S
// seconds after the first IMU sample the newest IMU-rate state (with its covariance) is kept as the
// supervisor's backup would be, the smoother is destroyed, every input of the next G_S seconds
// (default 0.6: kill, RestartSec, start-up) is lost, and a new smoother starts from that state
// (FixedLagSmoother::InitialiseFromState) with the inputs that follow; --restart-no-prior starts it
// without that state (no backup: it initialises in motion from radar, or waits for a standstill).
#include <cstdio>
#include <string>
#include <utility>

#include "offline_run.h"
#include "roamer/cli/cli.h"

int main(int argc, char** argv) {
  using roamer::offline::OfflineRun;
  roamer::offline::OfflineOptions options;
  CLI::App app{"Runs the fixed-lag smoother on a simulated dataset (or an input log) without DDS.", "roamer_offline"};
  roamer::offline::AddOfflineOptions(app, &options);
  if (auto code = roamer::cli::Parse(app, argc, argv, 1)) return *code;
  const bool quiet = options.quiet;
  const std::string out_dir = options.out_dir;
  OfflineRun run(std::move(options));
  run.SetProgress([](const std::string& line) { std::fprintf(stderr, "roamer_offline: %s\n", line.c_str()); });
  const auto result = run.Run();
  if (!result) {
    std::fprintf(stderr, "roamer_offline: %s\n", result.reason.c_str());
    return 1;
  }
  const roamer::offline::OfflineSummary& s = *result;
  if (!quiet)
    std::fprintf(stderr, "roamer_offline: %s %s: %zu states, %.1f s of data in %.2f s (%.1fx real time), solve p50 %.2f ms p99 %.2f ms max %.2f ms\n",
                 s.mode.c_str(), out_dir.c_str(), s.states, s.data_s, s.wall_s, s.wall_s > 0 ? s.data_s / s.wall_s : 0.0,
                 s.solve_ms_p50, s.solve_ms_p99, s.solve_ms_max);
  if (s.states == 0) {
    std::fprintf(stderr, "roamer_offline: the smoother produced no state (%s)\n", s.initialisation_status.c_str());
    return 2;
  }
  return 0;
}
