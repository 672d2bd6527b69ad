// Time to synthesise one full beam (12 × 256 × 512 float32) on one core, full model, over a
// bumpy terrain with a generated scene. Run: build/<dir>/tests/sim_radar/bench_beam_synthesis
#include <benchmark/benchmark.h>

#include "radar_test_util.h"
#include "roamer/sim/radar_beam_synthesizer.h"

namespace roamer::sim {
namespace {

void BM_SynthesizeBeam(benchmark::State& st) {
  const VehicleParams veh = test::TestVehicle();
  const test::BumpyTerrain terrain;
  RadarSimParams params;
  if (st.range(0) == 0) {  // noise + clutter only
    params.objects_enabled = params.movers_enabled = params.leakage_enabled = false;
    params.interference_enabled = params.window_sidelobes_enabled = params.antenna_sidelobes_enabled = false;
  }
  const RadarScene scene = RadarScene::Generate(terrain, test::StraightRoute(terrain, -50, 1000), params, 1);
  const BeamSynthesizer syn(veh, params, terrain, scene, 2);
  RadarBeam beam;
  uint64_t n = 0;
  for (auto _ : st) {
    const ScheduledBeam sb = ScheduleBeam(veh.radar_sweep, n, 0);
    const TruthState s = test::MakeState(terrain, 0.15 * n, 0.0, 1.0, 0.02 * std::sin(0.1 * n), 0.02 * std::cos(0.07 * n),
                                         0.0, {10.0, 0, 0}, {0.01, 0.02, 0.05}, sb.t_s);
    syn.Synthesize(s, n, sb.azimuth_rad, sb.elevation_rad, sb.stamp_ns, &beam);
    benchmark::DoNotOptimize(beam.power.data());
    ++n;
  }
  st.SetLabel(st.range(0) ? "full model" : "noise+clutter, main lobe only");
  st.counters["beams_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SynthesizeBeam)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace roamer::sim

BENCHMARK_MAIN();
