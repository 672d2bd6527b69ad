#include "offline_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "roamer/cli/cli.h"
#include "roamer/config/estimation_yaml.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/core/time.h"
#include "roamer/estimation/estimate_writer.h"
#include "roamer/estimation/prior_event.h"
#include "roamer/estimation/smoother.h"
#include "roamer/formats/tum.h"

namespace roamer::offline {

void AddOfflineOptions(CLI::App& app, OfflineOptions* o) {
  app.add_option("--dataset", o->in.dataset_dir, "dataset folder written by roamer_sim");
  app.add_option("--out", o->out_dir, "output folder (created)")->required();
  app.add_option("--mode", o->mode, "factors: overrides smoother.mode")->check(CLI::IsMember(EnumNameList<estimation::FusionMode>()));
  app.add_option("--radar-factor", o->radar_factor, "overrides smoother.radar_factor")
      ->check(CLI::IsMember(EnumNameList<estimation::RadarFactorType>()));
  app.add_option("--dropout", o->dropout_s, "withhold LiDAR factors in [START_S, END_S] (dataset time)")
      ->expected(2)
      ->type_name("START_S END_S")
      ->check(cli::kNonNegative);
  app.add_option("--radar-log", o->in.radar_log, "precomputed radar measurements (roamer_radar_offline)");
  app.add_option("--radar-threads", o->in.radar_threads, "threads for the radar pass without --radar-log")
      ->check(cli::kUnsigned & CLI::Range(1, 256));
  app.add_option("--radar-source", o->in.radar_source,
                 "radar input: auto (point clouds of an imported dataset, else beams), beams or pointcloud")
      ->check(CLI::IsMember({"auto", "beams", "pointcloud"}));
  app.add_option("--config-dir", o->config_dir, "folder of the service YAML files");
  app.add_option_function<std::vector<std::string>>(
         "--set",
         [o](const std::vector<std::string>& kvs) {
           for (const auto& kv : kvs) {
             const size_t eq = kv.find('=');
             if (eq == std::string::npos || eq == 0)
               throw CLI::ValidationError("--set", "expected smoother.key=value, got '" + kv + "'");
             o->sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
           }
         },
         "override one key of fusion_smoother.yaml (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  app.add_option("--record-inputs", o->record, "write the smoother's input log");
  app.add_option("--replay-inputs", o->replay, "feed an input log instead of the dataset");
  auto* restart = app.add_option("--restart-at", o->restart_at_s, "kill and restart the smoother T_S after the first IMU sample")
                      ->check(cli::kNonNegative);
  app.add_option("--restart-gap", o->restart_gap_s, "inputs lost across the restart [s]")
      ->check(cli::kNonNegative)
      ->needs(restart);
  app.add_flag("--restart-no-prior", o->restart_no_prior, "restart without the backed-up state")->needs(restart);
  app.add_flag("--quiet", o->quiet, "no progress lines");
}

namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

/// The options' own consistency; fills the dropout into the input options.
Status CheckOptions(OfflineOptions* o) {
  if (o->in.dataset_dir.empty() && o->replay.empty()) return Status::Error("give --dataset or --replay-inputs (see --help)");
  if (!o->dropout_s.empty()) {
    if (o->dropout_s[1] < o->dropout_s[0]) {
      char why[128];
      std::snprintf(why, sizeof why, "--dropout: end %g s is before start %g s", o->dropout_s[1], o->dropout_s[0]);
      return Status::Error(why);
    }
    o->in.lidar_dropout = true;
    o->in.dropout_start_s = o->dropout_s[0];
    o->in.dropout_end_s = o->dropout_s[1];
  }
  if (o->restart_at_s >= 0.0 && !o->record.empty()) {
    // A replay of such a log would feed the restart prior to the smoother that is still running.
    return Status::Error("--record-inputs cannot record a --restart-at run (one log, two smoothers)");
  }
  o->in.imu_config = o->config_dir + "/imu_can_reader.yaml";
  o->in.lidar_config = o->config_dir + "/lidar_bridge.yaml";
  o->in.radar_config = o->config_dir + "/radar_driver.yaml";
  return Status::Ok();
}

/// fusion_smoother.yaml's smoother section with the command line's overrides. Throws on a bad file.
estimation::SmootherParams LoadSmootherParams(const OfflineOptions& o) {
  auto cfg = config::ParamReader::FromFile(o.config_dir + "/fusion_smoother.yaml");
  for (const auto& [k, val] : o.sets) cfg.Override(k, val);
  if (!o.mode.empty()) cfg.Override("smoother.mode", o.mode);
  if (!o.radar_factor.empty()) cfg.Override("smoother.radar_factor", o.radar_factor);
  estimation::SmootherParams sp = config::LoadSmoother(cfg.Child("smoother"));
  // Never wall time: degradation here follows only the load events of a replayed input log.
  sp.degradation.solve_budget_s = 0.0;
  return sp;
}

}  // namespace

void OfflineRun::Progress(const char* format, ...) const {
  if (o_.quiet || !progress_) return;
  char line[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  progress_(line);
}

Result<OfflineSummary> OfflineRun::Run() {
  using R = Result<OfflineSummary>;
  if (Status s = CheckOptions(&o_); !s) return R::Error(s.reason);
  const InputOptions& in = o_.in;
  const std::string& out_dir = o_.out_dir;
  try {
    ::mkdir(out_dir.c_str(), 0755);
    const estimation::SmootherParams sp = LoadSmootherParams(o_);
    const std::string vehicle_path = in.dataset_dir.empty() ? o_.config_dir + "/vehicle.yaml"
                                                            : in.dataset_dir + "/vehicle.yaml";
    const VehicleParams vehicle = config::LoadVehicleFile(vehicle_path);

    const auto t_inputs = std::chrono::steady_clock::now();
    InputReport rep;
    std::vector<formats::InputEvent> events = o_.replay.empty() ? BuildInputs(in, &rep) : ReadInputLog(o_.replay);
    const double inputs_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_inputs).count();
    Progress("%zu events (imu %zu, lidar factors %zu of %zu poses, withheld %zu, radar %zu %s, %zu valid) in %.1f s",
             events.size(), rep.imu_samples, rep.lidar_factors, rep.lidar_poses, rep.lidar_withheld,
             rep.radar_beams, rep.radar_source == "pointcloud" ? "scans" : "beams", rep.radar_valid, inputs_s);
    if (rep.radar_source == "pointcloud")
      Progress("point-cloud radar: %zu scans degenerate, %zu without consensus, %zu points dropped",
               rep.radar_scans_degenerate, rep.radar_scans_no_consensus, rep.radar_points_dropped);

    estimation::EstimateWriter writer;
    if (auto s = writer.Open(out_dir + "/trajectory.tum", out_dir + "/velocity.csv"); !s) throw std::runtime_error(s.reason);
    size_t states = 0;
    std::vector<double> solve_ms;
    std::vector<formats::TumPose> smoothed;
    std::unique_ptr<estimation::FixedLagSmoother> smoother;
    std::FILE* solves_csv = std::fopen((out_dir + "/solves.csv").c_str(), "w");
    if (solves_csv) std::fprintf(solves_csv, "t_s,iterations,converged,nodes,residual_blocks,initial_cost,final_cost,solve_ms\n");
    // Online calibration (smoother.calibration.*): the estimate after every solve.
    std::FILE* calib_csv =
        sp.calibration.Any() ? std::fopen((out_dir + "/calibration.csv").c_str(), "w") : nullptr;
    if (calib_csv)
      std::fprintf(calib_csv, "t_s,radar_time_offset_s,radar_time_offset_sigma_s,radar_rot_x_rad,radar_rot_y_rad,"
                              "radar_rot_z_rad,radar_rot_x_sigma_rad,radar_rot_y_sigma_rad,radar_rot_z_sigma_rad,"
                              "time_offset_held,yaw_held,roll_pitch_held,lidar_time_offset_s,lidar_time_offset_sigma_s,"
                              "lidar_time_offset_held\n");
    auto make_smoother = [&]() {
      smoother = std::make_unique<estimation::FixedLagSmoother>(sp, vehicle);
      smoother->SetStateCallback([&](const estimation::EstimatorState& s) {
        writer.Write(s);
        ++states;
      });
      smoother->SetSmoothedCallback([&](const estimation::SmoothedOutput& o) {
        solve_ms.push_back(o.solve_time_s * 1e3);
        if (solves_csv)
          std::fprintf(solves_csv, "%.6f,%d,%d,%d,%d,%.6g,%.6g,%.4f\n", o.state.stamp_ns * 1e-9, o.iterations,
                       o.converged ? 1 : 0, o.nodes, o.residual_blocks, o.initial_cost, o.final_cost,
                       o.solve_time_s * 1e3);
        smoothed.push_back({o.state.stamp_ns, o.state.T_world_imu});
        if (calib_csv) {
          const estimation::CalibrationEstimate e = smoother->calibration();
          std::fprintf(calib_csv, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%d,%d,%.6f,%.6f,%d\n", o.state.stamp_ns * 1e-9,
                       e.radar_time_offset_s, e.radar_time_offset_sigma_s, e.radar_rotation_rad.x(),
                       e.radar_rotation_rad.y(), e.radar_rotation_rad.z(), e.radar_rotation_sigma_rad.x(),
                       e.radar_rotation_sigma_rad.y(), e.radar_rotation_sigma_rad.z(), e.radar_time_offset_held ? 1 : 0,
                       e.radar_yaw_held ? 1 : 0, e.radar_roll_pitch_held ? 1 : 0, e.lidar_time_offset_s,
                       e.lidar_time_offset_sigma_s, e.lidar_time_offset_held ? 1 : 0);
        }
      });
    };
    make_smoother();
    formats::InputLogWriter rec;
    if (!o_.record.empty()) {
      if (auto s = rec.Open(o_.record); !s) throw std::runtime_error(s.reason);
    }
    int64_t first_ns = 0, last_ns = 0;
    // Restart emulation: kWaiting for T, then kDown (inputs lost) until T + G, then kNone.
    enum class RestartPhase { kNone, kWaiting, kDown };
    RestartPhase restart_phase = o_.restart_at_s >= 0.0 ? RestartPhase::kWaiting : RestartPhase::kNone;
    std::optional<estimation::EstimatorState> backup;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& e : events) {
      if (restart_phase != RestartPhase::kNone) {
        const auto* imu = std::get_if<ImuSample>(&e);
        if (restart_phase == RestartPhase::kWaiting && imu && first_ns && imu->stamp_ns >= first_ns + SecondsToNs(o_.restart_at_s)) {
          backup = smoother->LatestState();
          smoother.reset();
          make_smoother();
          restart_phase = RestartPhase::kDown;
          if (backup) {
            const Mat6& pc = backup->pose_covariance_rot_pos;
            const Mat3& vc = backup->velocity_covariance_world;
            Progress("smoother restarted at %.3f s from its state at %.3f s (|v| %.2f m/s)",
                     NsToSeconds(imu->stamp_ns - first_ns), NsToSeconds(backup->stamp_ns - first_ns),
                     backup->v_world_mps.norm());
            Progress("backup sigma rot %.4f %.4f %.4f rad pos %.3f %.3f %.3f m vel %.3f %.3f %.3f m/s",
                     std::sqrt(pc(0, 0)), std::sqrt(pc(1, 1)), std::sqrt(pc(2, 2)), std::sqrt(pc(3, 3)),
                     std::sqrt(pc(4, 4)), std::sqrt(pc(5, 5)), std::sqrt(vc(0, 0)), std::sqrt(vc(1, 1)),
                     std::sqrt(vc(2, 2)));
          }
        }
        if (restart_phase == RestartPhase::kDown) {
          if (!imu || imu->stamp_ns < first_ns + SecondsToNs(o_.restart_at_s + o_.restart_gap_s)) continue;
          restart_phase = RestartPhase::kNone;
          if (o_.restart_no_prior) backup.reset();
          if (backup) {
            rec.Write(formats::InputEvent(estimation::ToPriorEvent(*backup)));
            smoother->InitialiseFromState(*backup);
          }
        }
      }
      rec.Write(e);
      if (const auto* imu = std::get_if<ImuSample>(&e)) {
        if (!first_ns) first_ns = imu->stamp_ns;
        last_ns = imu->stamp_ns;
      }
      smoother->AddEvent(e);
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (auto s = writer.Close(); !s) throw std::runtime_error(out_dir + ": " + s.reason);
    rec.Close();
    if (solves_csv) std::fclose(solves_csv);
    if (calib_csv) std::fclose(calib_csv);
    if (auto st = formats::WriteTumFile(out_dir + "/smoothed.tum", smoothed); !st) throw std::runtime_error(st.reason);

    OfflineSummary sum;
    sum.mode = estimation::ToString(sp.mode);
    sum.states = states;
    sum.data_s = (last_ns - first_ns) * 1e-9;
    sum.wall_s = wall_s;
    sum.solves = solve_ms.size();
    sum.solve_ms_p50 = Percentile(solve_ms, 0.5);
    sum.solve_ms_p99 = Percentile(solve_ms, 0.99);
    sum.solve_ms_max = Percentile(solve_ms, 1.0);
    sum.initialisation_status = smoother->InitialisationStatus();
    const auto& c = smoother->counters();
    nlohmann::ordered_json run;
    run["mode"] = sum.mode;
    run["radar_factor"] = EnumName(sp.radar_factor);
    run["lidar_dropout"] = in.lidar_dropout;
    run["states"] = sum.states;
    run["data_s"] = sum.data_s;
    run["wall_s"] = sum.wall_s;
    run["realtime_factor"] = wall_s > 0 ? sum.data_s / wall_s : 0.0;
    run["solves"] = sum.solves;
    run["solve_ms_p50"] = sum.solve_ms_p50;
    run["solve_ms_p99"] = sum.solve_ms_p99;
    run["solve_ms_max"] = sum.solve_ms_max;
    run["lidar_used"] = c.lidar_used;
    run["lidar_late_inserted"] = c.lidar_late_inserted;
    run["lidar_too_old_dropped"] = c.lidar_too_old_dropped;
    run["radar_used"] = c.radar_used;
    run["radar_too_old_dropped"] = c.radar_too_old_dropped;
    run["nodes_created"] = c.nodes_created;
    run["solve_failures"] = c.solve_failures;
    {
      // Conventions: a beam stamped t was taken at t - radar_time_offset_s (a LiDAR pose at
      // t - lidar_time_offset_s); R_imu_radar = R_nominal Exp(radar_rotation). null when that
      // state is not estimated.
      const estimation::CalibrationEstimate e = smoother->calibration();
      nlohmann::ordered_json cal;
      auto val = [](bool on, double v) { return on ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
      cal["radar_time_offset_s"] = val(e.radar_time_offset_enabled, e.radar_time_offset_s);
      cal["radar_time_offset_sigma_s"] = val(e.radar_time_offset_enabled, e.radar_time_offset_sigma_s);
      cal["radar_time_offset_held"] = e.radar_time_offset_enabled ? nlohmann::ordered_json(e.radar_time_offset_held) : nullptr;
      for (int i = 0; i < 3; ++i) {
        const char* ax[3] = {"x", "y", "z"};
        cal[std::string("radar_rotation_") + ax[i] + "_deg"] = val(e.radar_rotation_enabled, e.radar_rotation_rad[i] * 180.0 / M_PI);
        cal[std::string("radar_rotation_") + ax[i] + "_sigma_deg"] =
            val(e.radar_rotation_enabled, e.radar_rotation_sigma_rad[i] * 180.0 / M_PI);
      }
      cal["radar_yaw_held"] = e.radar_rotation_enabled ? nlohmann::ordered_json(e.radar_yaw_held) : nullptr;
      cal["lidar_time_offset_s"] = val(e.lidar_time_offset_enabled, e.lidar_time_offset_s);
      cal["lidar_time_offset_sigma_s"] = val(e.lidar_time_offset_enabled, e.lidar_time_offset_sigma_s);
      cal["lidar_time_offset_held"] = e.lidar_time_offset_enabled ? nlohmann::ordered_json(e.lidar_time_offset_held) : nullptr;
      run["calibration"] = cal;
    }
    std::ofstream js(out_dir + "/run.json");
    js << run.dump(2) << "\n";
    if (!js) throw std::runtime_error(out_dir + "/run.json: cannot write");
    return R::Ok(std::move(sum));
  } catch (const std::exception& e) {
    return R::Error(e.what());
  }
}

}  // namespace roamer::offline
