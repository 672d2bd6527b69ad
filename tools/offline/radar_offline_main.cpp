// roamer_radar_offline: synthesises every beam of a simulated dataset and reduces it with the
// radar driver's beam processor (CA-CFAR, trim, consensus), writing the measurements as an input
// log (R lines) that roamer_offline --radar-log reads, so the seven offline configurations of the
// demo share one radar pass. Also prints the radar figures against the truth.
//
//   roamer_radar_offline --dataset DIR --out FILE [--config config/radar_driver.yaml] [--threads N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "offline_inputs.h"

using namespace roamer;

int main(int argc, char** argv) {
  std::string dataset, out, config = std::string(ROAMER_DEFAULT_CONFIG_DIR) + "/radar_driver.yaml";
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--dataset") dataset = argv[i + 1];
    else if (k == "--out") out = argv[i + 1];
    else if (k == "--config") config = argv[i + 1];
    else if (k == "--threads") threads = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "roamer_radar_offline: unknown argument '%s'\n", k.c_str());
      return 1;
    }
  }
  if (dataset.empty() || out.empty()) {
    std::fprintf(stderr, "usage: roamer_radar_offline --dataset DIR --out FILE [--config FILE] [--threads N]\n");
    return 1;
  }
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const auto radar = offline::ComputeRadar(dataset, config, threads);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    formats::InputLogWriter w;
    if (auto s = w.Open(out); !s) throw std::runtime_error(s.reason);
    size_t valid = 0;
    for (const auto& r : radar) {
      w.Write(r);
      valid += r.valid;
    }
    w.Close();
    std::fprintf(stderr, "roamer_radar_offline: %zu beams (%zu valid, %.1f%%) in %.1f s on %d threads (%.2f ms/beam/thread)\n",
                 radar.size(), valid, radar.empty() ? 0.0 : 100.0 * valid / radar.size(), wall, threads,
                 radar.empty() ? 0.0 : wall * 1e3 * threads / radar.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_radar_offline: %s\n", e.what());
    return 1;
  }
  return 0;
}
