// roamer_radar_offline: synthesises every beam of a simulated dataset and reduces it with the
// radar driver's beam processor (CA-CFAR, trim, consensus), writing the measurements as an input
// log (R lines) that roamer_offline --radar-log reads, so the seven offline configurations of the
// demo share one radar pass. Also prints the radar figures against the truth.
//
//   roamer_radar_offline --dataset DIR --out FILE [--config config/radar_driver.yaml] [--threads N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "offline_inputs.h"
#include "roamer/cli/cli.h"

using namespace roamer;

namespace {

struct Options {
  std::string dataset, out, config = std::string(ROAMER_DEFAULT_CONFIG_DIR) + "/radar_driver.yaml";
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

void AddOptions(CLI::App& app, Options* o) {
  app.add_option("--dataset", o->dataset, "dataset folder written by roamer_sim")->required();
  app.add_option("--out", o->out, "input log to write (R lines)")->required();
  app.add_option("--config", o->config, "radar driver YAML (DSP parameters)")->capture_default_str();
  app.add_option("--threads", o->threads, "threads for synthesis and processing")->capture_default_str()->check(cli::kUnsigned & CLI::Range(1, 256));
}

int Run(const Options& o) {
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const auto radar = offline::ComputeRadar(o.dataset, o.config, o.threads);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    formats::InputLogWriter w;
    if (auto s = w.Open(o.out); !s) throw std::runtime_error(s.reason);
    size_t valid = 0;
    for (const auto& r : radar) {
      w.Write(r);
      valid += r.valid;
    }
    w.Close();
    std::fprintf(stderr, "roamer_radar_offline: %zu beams (%zu valid, %.1f%%) in %.1f s on %d threads (%.2f ms/beam/thread)\n",
                 radar.size(), valid, radar.empty() ? 0.0 : 100.0 * valid / radar.size(), wall, o.threads,
                 radar.empty() ? 0.0 : wall * 1e3 * o.threads / radar.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_radar_offline: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Runs the radar driver's beam processing over every beam of a simulated dataset.",
               "roamer_radar_offline"};
  AddOptions(app, &o);
  if (auto code = cli::Parse(app, argc, argv, 1)) return *code;
  return Run(o);
}
