// Throughput of the MCAP writer and the strict reader (full validation: CRCs, indexes, summary).
// State messages are ~900 bytes of CDR at 400 Hz; IMU ~110 bytes at 400 Hz.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "roamer/mcap/reader.h"
#include "roamer/mcap/writer.h"

using namespace roamer::mcap;

namespace {

std::vector<uint8_t> MakeFile(size_t messages, size_t payload) {
  std::vector<uint8_t> bytes;
  auto w = McapWriter::Open(std::make_unique<VectorSink>(&bytes));
  const uint16_t ch = *(*w)->AddChannel(0, "roamer/state", "cdr");
  std::vector<uint8_t> p(payload, 0x5A);
  for (size_t i = 0; i < messages; ++i)
    (void)(*w)->WriteMessage({ch, static_cast<uint32_t>(i), 1000 + i * 2500000ull,
                              1000 + i * 2500000ull, p.data(), p.size()});
  (void)(*w)->Close();
  return bytes;
}

void BM_Write(benchmark::State& state) {
  const size_t payload = static_cast<size_t>(state.range(0));
  std::vector<uint8_t> p(payload, 0x5A);
  for (auto _ : state) {
    std::vector<uint8_t> bytes;
    bytes.reserve(10000 * (payload + 64));
    auto w = McapWriter::Open(std::make_unique<VectorSink>(&bytes));
    const uint16_t ch = *(*w)->AddChannel(0, "roamer/state", "cdr");
    for (uint32_t i = 0; i < 10000; ++i)
      (void)(*w)->WriteMessage(
          {ch, i, 1000 + i * 2500000ull, 1000 + i * 2500000ull, p.data(), p.size()});
    (void)(*w)->Close();
    benchmark::DoNotOptimize(bytes.data());
  }
  state.SetItemsProcessed(state.iterations() * 10000);
  state.SetBytesProcessed(state.iterations() * 10000 * static_cast<int64_t>(payload));
}
BENCHMARK(BM_Write)->Arg(110)->Arg(900);

void BM_Read(benchmark::State& state) {
  const size_t payload = static_cast<size_t>(state.range(0));
  const std::vector<uint8_t> file = MakeFile(10000, payload);
  for (auto _ : state) {
    auto r = McapReader::FromBytes(file);
    benchmark::DoNotOptimize(r->messages().data());
  }
  state.SetItemsProcessed(state.iterations() * 10000);
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(file.size()));
}
BENCHMARK(BM_Read)->Arg(110)->Arg(900);

}  // namespace

BENCHMARK_MAIN();
