// bench_radar_beam: one full beam (12 × 256 × 512 float maps in memory) → radial speed, on one
// core, next to the direct windowed CA-CFAR of the same beam. Before timing, it checks that the
// summed-area-table CFAR and the direct CFAR give identical detections on that beam, and after
// timing it prints the speed-up ratio.
//   build/…/tests/radar/bench_radar_beam --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "roamer/radar/beam_processor.h"
#include "roamer/radar/beam_validator.h"
#include "roamer/radar/synthetic_beam.h"

namespace {

using namespace roamer;
using namespace roamer::radar;

const RadarWaveform& Wf() {
  static const RadarWaveform wf;  // 256 × 512, 12 pixels (config/vehicle.yaml values)
  return wf;
}

const RadarBeam& Beam() {
  static const RadarBeam beam = [] {
    RadarBeam b;
    SyntheticBeamSpec spec;
    spec.v_radar_mps = Vec3(8.0, 0.5, -0.2);
    spec.interferers = 20;
    SynthesizeBeam(Wf(), spec, 0.05, -0.04, 1, 1, 2024, &b);
    return b;
  }();
  return beam;
}

RadarProcessorParams Params(bool envelope_only) {
  RadarProcessorParams p;  // in-class defaults = config/radar_driver.yaml defaults
  p.trim.cfar_envelope_only = envelope_only;
  return p;
}

// Validation + trimmed CFAR + voting + consensus: what the driver does per beam.
void BM_BeamToRadialSpeed(benchmark::State& state) {
  BeamProcessor proc(Params(true), Wf());
  BeamValidator validator(Wf());
  RadarBeam beam = Beam();
  for (auto _ : state) {
    beam.stamp_ns += 1;
    benchmark::DoNotOptimize(validator.Check(beam));
    auto m = proc.Process(beam);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BeamToRadialSpeed)->Unit(benchmark::kMillisecond);

// The two parts of the pipeline on their own.
void BM_ValidateBeam(benchmark::State& state) {
  BeamValidator validator(Wf());
  RadarBeam beam = Beam();
  for (auto _ : state) {
    beam.stamp_ns += 1;
    benchmark::DoNotOptimize(validator.Check(beam));
  }
}
BENCHMARK(BM_ValidateBeam)->Unit(benchmark::kMillisecond);

void BM_ProcessBeam(benchmark::State& state) {
  BeamProcessor proc(Params(true), Wf());
  for (auto _ : state) {
    auto m = proc.Process(Beam());
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_ProcessBeam)->Unit(benchmark::kMillisecond);

// Same without trimming the CFAR to the envelope (CFAR on all 12 × 256 × 512 cells).
void BM_BeamToRadialSpeedFullMapCfar(benchmark::State& state) {
  BeamProcessor proc(Params(false), Wf());
  for (auto _ : state) {
    auto m = proc.Process(Beam());
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BeamToRadialSpeedFullMapCfar)->Unit(benchmark::kMillisecond);

const CellRect kFull{0, 256, 0, 512};

// CFAR alone on the whole beam, summed-area table.
void BM_CfarSatFullBeam(benchmark::State& state) {
  CaCfar cfar(CfarParams{});
  std::vector<uint8_t> det(Wf().cells_per_pixel());
  for (auto _ : state) {
    int n = 0;
    for (int i = 0; i < Wf().pixels(); ++i)
      n += cfar.Detect(Beam().pixel(i), 256, 512, kFull, det.data());
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_CfarSatFullBeam)->Unit(benchmark::kMillisecond);

// CFAR alone on the whole beam, direct windowed sums (273-cell window with the defaults).
void BM_CfarDirectFullBeam(benchmark::State& state) {
  std::vector<uint8_t> det(Wf().cells_per_pixel());
  for (auto _ : state) {
    int n = 0;
    for (int i = 0; i < Wf().pixels(); ++i)
      n += CaCfarDirect(CfarParams{}, Beam().pixel(i), 256, 512, kFull, det.data());
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_CfarDirectFullBeam)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Collects CPU times per benchmark (the machine is shared, so wall time includes waiting for a
// core; CPU time is the work done) (median when repeated) to print the ratio.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const std::string base = name.substr(0, name.find('/'));
      const std::string key = base.substr(0, base.find("_median"));
      times_ms_[key] = r.GetAdjustedCPUTime();  // CPU time, in the benchmark's unit (ms)
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double Get(const std::string& k) const {
    auto it = times_ms_.find(k);
    return it == times_ms_.end() ? -1.0 : it->second;
  }

 private:
  std::map<std::string, double> times_ms_;
};

bool DetectionsIdentical(long* total) {
  CaCfar cfar(CfarParams{});
  std::vector<uint8_t> a(Wf().cells_per_pixel()), b(Wf().cells_per_pixel());
  *total = 0;
  for (int i = 0; i < Wf().pixels(); ++i) {
    *total += cfar.Detect(Beam().pixel(i), 256, 512, kFull, a.data());
    CaCfarDirect(CfarParams{}, Beam().pixel(i), 256, 512, kFull, b.data());
    if (a != b) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long total = 0;
  const bool same = DetectionsIdentical(&total);
  std::printf("check: summed-area-table and direct CA-CFAR detections on the beam: %s (%ld "
              "detections in 12 x 256 x 512 cells)\n",
              same ? "IDENTICAL" : "DIFFERENT", total);
  BeamProcessor proc(Params(true), Wf());
  const auto m = proc.Process(Beam());
  std::printf("beam result: valid=%d reason=%s radial_speed=%.3f m/s votes=%d\n", m.valid,
              ToString(m.reason), m.radial_speed_mps, m.votes);
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double sat = reporter.Get("BM_CfarSatFullBeam"), direct = reporter.Get("BM_CfarDirectFullBeam");
  const double pipe = reporter.Get("BM_BeamToRadialSpeed");
  if (sat > 0 && direct > 0)
    std::printf("CA-CFAR full beam: summed-area table %.3f ms, direct %.1f ms, ratio %.1fx "
                "(goal >= 20x); detections %s\n",
                sat, direct, direct / sat, same ? "identical" : "DIFFERENT");
  if (pipe > 0 && direct > 0)
    std::printf("beam -> radial speed (validator + trimmed CFAR + consensus): %.3f ms (target <= "
                "1 ms); direct full-beam CFAR / pipeline = %.1fx\n",
                pipe, direct / pipe);
  benchmark::Shutdown();
  return same ? 0 : 1;
}
