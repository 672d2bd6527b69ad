// libFuzzer target: radar beam records as the TCP adapter frames them (formats/beam_file.h): the
// 8-byte prefix gives the record length, then the record is decoded. The input is a byte stream of
// records, walked as the adapter walks its receive buffer. Besides ASan/UBSan: a framed length is
// within the documented bound, every rejection says why, an accepted beam has consistent
// dimensions and finite non-negative power, and it re-encodes to a record that decodes to the same beam.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "roamer/formats/beam_file.h"

using namespace roamer;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  size_t head = 0;
  while (size - head >= formats::kBeamRecordPrefixBytes) {
    size_t n = 0;
    const Status peek = formats::PeekBeamRecordBytes(data + head, &n);
    if (!peek) {
      if (peek.reason.empty()) std::abort();
      ++head;  // resynchronise one byte on, as a reader hunting for the next magic would
      continue;
    }
    if (n < formats::kBeamRecordOverheadBytes || n > formats::kBeamMaxRecordBytes) std::abort();
    if (n > size - head) break;  // the rest of the record has not arrived
    // Random bytes almost never carry a matching CRC: every other input has it made right, so the
    // checks behind it (version, dimensions, angles, power) see mutated values.
    std::vector<uint8_t> record(data + head, data + head + n);
    if (size % 2) {
      const uint32_t crc = formats::Crc32(record.data(), n - 4);
      std::memcpy(record.data() + n - 4, &crc, 4);  // little-endian host, as the codec assumes
    }
    RadarBeam beam;
    const Status st = formats::DecodeBeamRecord(record.data(), n, &beam);
    if (!st) {
      if (st.reason.empty()) std::abort();
    } else {
      const size_t cells = static_cast<size_t>(beam.n_pixels) * beam.n_range * beam.n_doppler;
      if (beam.power.size() != cells || formats::BeamRecordBytes(beam.n_range, beam.n_doppler, beam.n_pixels) != n)
        std::abort();
      for (float v : beam.power)
        if (!std::isfinite(v) || v < 0.0f) std::abort();
      std::vector<uint8_t> again;
      RadarBeam back;
      if (!formats::EncodeBeamRecord(beam, &again) || again.size() != n ||
          !formats::DecodeBeamRecord(again.data(), again.size(), &back))
        std::abort();
      if (back.seq != beam.seq || back.stamp_ns != beam.stamp_ns ||
          std::memcmp(&back.azimuth_rad, &beam.azimuth_rad, sizeof(double)) != 0 ||
          std::memcmp(&back.elevation_rad, &beam.elevation_rad, sizeof(double)) != 0 ||
          std::memcmp(back.power.data(), beam.power.data(), cells * sizeof(float)) != 0)
        std::abort();
    }
    head += n;
  }
  return 0;
}
