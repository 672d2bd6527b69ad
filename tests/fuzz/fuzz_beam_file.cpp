// libFuzzer target: the beam file reader (formats/beam_file.h). The input is written to a private
// temporary file and opened as a .rbeam; every beam the header promises is read (at most 8, to
// keep runs short). Besides ASan/UBSan: rejections say why, the header the reader accepts is
// within the documented bounds, and accepted beams match it.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "roamer/formats/beam_file.h"

using namespace roamer;

static std::string TempPath() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/fuzz_beam_file." + std::to_string(::getpid()) + ".rbeam";
  }();
  return path;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = TempPath();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  // Every other input gets a correct header CRC (random bytes almost never have one), so the
  // checks behind it see mutated headers.
  std::vector<uint8_t> bytes(data, data + size);
  if (size >= formats::kBeamFileHeaderBytes && (size % 2)) {
    const uint32_t crc = formats::Crc32(bytes.data(), 60);
    std::memcpy(bytes.data() + 60, &crc, 4);
  }
  if (size && std::fwrite(bytes.data(), 1, size, f) != size) std::abort();
  std::fclose(f);
  formats::BeamFileReader reader;
  const Status st = reader.Open(path);
  if (!st) {
    if (st.reason.empty()) std::abort();
  } else {
    const formats::BeamFileInfo& info = reader.info();
    if (info.n_range <= 0 || info.n_range > formats::kBeamMaxDimension || info.n_doppler <= 0 ||
        info.n_doppler > formats::kBeamMaxDimension || info.n_pixels <= 0 || info.n_pixels > formats::kBeamMaxPixels)
      std::abort();
    if (!std::isfinite(info.range_res_m) || !std::isfinite(info.doppler_res_mps)) std::abort();
    (void)reader.Waveform();
    for (uint64_t i = 0; i < info.beam_count && i < 8; ++i) {
      RadarBeam beam;
      const Status r = reader.Read(i, &beam);
      if (!r) {
        if (r.reason.empty()) std::abort();
        continue;
      }
      if (beam.n_range != info.n_range || beam.n_doppler != info.n_doppler || beam.n_pixels != info.n_pixels)
        std::abort();
    }
    RadarBeam past;
    if (reader.Read(info.beam_count, &past)) std::abort();  // one past the end is an error
  }
  std::remove(path.c_str());
  return 0;
}
