// bench_smoother: thread CPU per update (p50, mean, p99, max), the newest node's covariance apart,
// the whole run as a multiple of real time, one core, and the run's accuracy against the truth, on
// the synthetic drive of tests/estimation/synthetic_drive.h (60 s by default).
//   bench_smoother [--policy grid|per_imu] [--node-period S] [--solve-period S]
//                  [--mode LI|RI|LRI] [--radar radial|forward]
//                  [--solver dense_schur|sparse_normal_cholesky|dense_qr|block_elimination] [--iterations N]
//                  [--no-covariance] [--relinearize-threshold T] [--duration S] [--seed N]
// The last line ("bench_smoother_run: ...") is one line per run, the one the README tables quote.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <time.h>

#include "harness.h"
#include "roamer/estimation/smoother.h"

using namespace roamer;
using namespace roamer::estimation;
using namespace roamer::smoother_test;

namespace {
/// CPU time of this thread [s]: on a machine shared with other jobs, wall time measures the
/// scheduler; thread CPU time measures the estimator.
double ThreadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  SmootherParams p;
  double duration = 60.0;
  uint32_t seed = 21;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value for %s\n", a.c_str());
        std::exit(1);
      }
      return argv[++i];
    };
    if (a == "--policy") {
      p.node_policy = next() == "per_imu" ? NodePolicy::kPerImu : NodePolicy::kGrid;
    } else if (a == "--node-period") {
      p.node_period_s = std::stod(next());
      // A LiDAR node replaces a grid node at most half a period away (SmootherParams::Validate).
      p.min_node_gap_s = std::min(p.min_node_gap_s, 0.5 * p.node_period_s);
    } else if (a == "--solve-period") {
      p.solve_period_s = std::stod(next());
    } else if (a == "--mode") {
      const std::string m = next();
      p.mode = m == "LI" ? FusionMode::kLI : m == "RI" ? FusionMode::kRI : FusionMode::kLRI;
    } else if (a == "--radar") {
      p.radar_factor = next() == "forward" ? RadarFactorType::kForward : RadarFactorType::kRadial;
    } else if (a == "--solver") {
      const std::string s = next();
      p.linear_solver = s == "sparse_normal_cholesky" ? LinearSolver::kSparseNormalCholesky
                        : s == "dense_qr"             ? LinearSolver::kDenseQr
                        : s == "block_elimination"    ? LinearSolver::kBlockElimination
                                                      : LinearSolver::kDenseSchur;
    } else if (a == "--iterations") {
      p.max_iterations = std::stoi(next());
    } else if (a == "--relinearize-threshold") {
      p.relinearize_threshold = std::stod(next());
    } else if (a == "--no-covariance") {
      p.compute_covariance = false;
    } else if (a == "--duration") {
      duration = std::stod(next());
    } else if (a == "--seed") {
      seed = static_cast<uint32_t>(std::stoul(next()));
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 1;
    }
  }
  p.radar_sigma_mps = 0.05;
  if (Status s = p.Validate(); !s) {
    std::fprintf(stderr, "invalid params: %s\n", s.reason.c_str());
    return 1;
  }
  const VehicleParams vehicle = TestVehicle();
  const SyntheticData d = Generate(AnalyticDrive(DriveSpec{}), vehicle, NoiseSpec{}, duration, seed);
  const auto stream = MakeStream(d, 0.08, 0.02);

  FixedLagSmoother s(p, vehicle);
  std::vector<double> solve_ms, cov_ms;
  std::vector<int> nodes;
  // Work per solve: LM iterations (as Ceres counts them), how many solves stopped at the cap
  // without converging, and (block_elimination) passes over the terms and what each term did.
  double sum_iterations = 0, sum_passes = 0, sum_evaluated = 0, sum_reused = 0, sum_linear = 0;
  size_t at_cap = 0;
  s.SetSmoothedCallback([&](const SmoothedOutput& o) {
    sum_iterations += o.iterations;
    if (!o.converged && o.iterations >= p.max_iterations + 1) ++at_cap;
    sum_passes += o.work.linearisations;
    sum_evaluated += o.work.terms_evaluated;
    sum_reused += o.work.terms_reused;
    sum_linear += o.work.terms_linear_model;
    solve_ms.push_back(o.solve_time_s * 1e3);
    cov_ms.push_back(s.counters().last_covariance_time_s * 1e3);
    nodes.push_back(o.nodes);
  });
  std::vector<EstimatorState> states;
  states.reserve(d.imu.size());
  s.SetStateCallback([&](const EstimatorState& st) { states.push_back(st); });
  std::vector<double> update_cpu_ms;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuS();
  for (const StreamItem& it : stream) {
    switch (it.kind) {
      case StreamItem::kImu: {
        const uint64_t solves = s.counters().solves;
        const double c0 = ThreadCpuS();
        s.AddImu(it.imu);
        if (s.counters().solves != solves) update_cpu_ms.push_back((ThreadCpuS() - c0) * 1e3);
        break;
      }
      case StreamItem::kLidar: s.AddLidar(it.lidar); break;
      case StreamItem::kRadar: s.AddRadar(it.radar); break;
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = ThreadCpuS() - cpu0;
  if (solve_ms.empty() || states.empty()) {
    std::fprintf(stderr, "no solves\n");
    return 2;
  }
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
  };
  auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  const Alignment al = AlignAt(states.front(), TruthAt(d, states.front().stamp_ns));
  const ErrorStats e = Score(states, d, al, 8.0, duration);
  double mean_nodes = 0;
  for (int n : nodes) mean_nodes += n;
  mean_nodes /= nodes.size();
  std::printf("bench_smoother: policy=%s node_period=%.3fs solve_period=%.3fs mode=%s radar=%s solver=%s "
              "iterations=%d covariance=%d relinearize_threshold=%g drive=%.0fs seed=%u\n",
              ToString(p.node_policy), p.node_period_s, p.solve_period_s, ToString(p.mode),
              ToString(p.radar_factor), ToString(p.linear_solver), p.max_iterations,
              p.compute_covariance ? 1 : 0, p.relinearize_threshold, duration, seed);
  std::printf("  solves %zu, mean window nodes %.1f\n", solve_ms.size(), mean_nodes);
  const double n_solves = static_cast<double>(solve_ms.size());
  std::printf("  per solve: iterations %.2f (at the cap unconverged: %zu of %zu), passes over the terms %.2f, "
              "terms evaluated %.1f, reused bit for bit %.1f, by linear model %.1f\n",
              sum_iterations / n_solves, at_cap, solve_ms.size(), sum_passes / n_solves, sum_evaluated / n_solves,
              sum_reused / n_solves, sum_linear / n_solves);
  std::printf("  per-update time, thread CPU [ms]: p50 %.3f  mean %.3f  p99 %.3f  max %.3f\n",
              pct(update_cpu_ms, 0.5), mean(update_cpu_ms), pct(update_cpu_ms, 0.99), pct(update_cpu_ms, 1.0));
  std::printf("  per-update solve time, wall [ms]: p50 %.3f  p99 %.3f  max %.3f\n",
              pct(solve_ms, 0.5), pct(solve_ms, 0.99), pct(solve_ms, 1.0));
  std::printf("  covariance (in the update), wall [ms]: p50 %.3f  mean %.3f  p99 %.3f\n",
              pct(cov_ms, 0.5), mean(cov_ms), pct(cov_ms, 0.99));
  std::printf("  whole run: %.3f s CPU (%.3f s wall) for %.1f s of data = %.1fx real time on CPU (%.1fx wall), one thread\n",
              cpu_s, wall_s, duration, duration / cpu_s, duration / wall_s);
  std::printf("  accuracy (t >= 8 s): v_body_rmse %.4f m/s  fwd %.4f  lat %.4f  vert %.4f  pos_final %.3f m  rot_max %.3f deg\n",
              e.v_body_rmse, e.v_fwd_rmse, e.v_lat_rmse, e.v_vert_rmse, e.pos_final, e.rot_max_deg);
  std::printf("bench_smoother_run: policy=%s node_period=%.3f solve_period=%.3f nodes=%.1f updates=%zu "
              "cpu_ms p50=%.3f mean=%.3f p99=%.3f max=%.3f cov_ms mean=%.3f realtime=%.1fx "
              "v_rmse fwd=%.4f lat=%.4f vert=%.4f evals_per_solve=%.1f\n",
              ToString(p.node_policy), p.node_period_s, p.solve_period_s, mean_nodes, update_cpu_ms.size(),
              pct(update_cpu_ms, 0.5), mean(update_cpu_ms), pct(update_cpu_ms, 0.99), pct(update_cpu_ms, 1.0),
              mean(cov_ms), duration / cpu_s, e.v_fwd_rmse, e.v_lat_rmse,
              e.v_vert_rmse, sum_evaluated / n_solves);
  return 0;
}
