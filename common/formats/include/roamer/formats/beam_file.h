#pragma once
// Radar beam records and beam files (.rbeam): the range-Doppler maps of RadarBeam, binary,
// little-endian, with a CRC-32 (IEEE 802.3 / zlib crc32 polynomial, reflected, init and xorout
// 0xFFFFFFFF; check value "123456789" → 0xCBF43926) on the file header and on every beam.
//
// File = header (64 bytes) followed by beam_count beam records of identical size:
//   off size  field
//     0   8   magic "RMRBEAMS"
//     8   4   uint32 version (= 1)
//    12   4   uint32 header_bytes (= 64)
//    16   4   int32 n_range        (rows of each map)
//    20   4   int32 n_doppler      (columns of each map)
//    24   4   int32 n_pixels       (maps per beam; 12 for the EchoDrive)
//    28   4   uint32 reserved (0)
//    32   8   uint64 beam_count    (written by BeamFileWriter::Close)
//    40   8   float64 range_res_m
//    48   8   float64 doppler_res_mps
//    56   4   uint32 reserved (0)
//    60   4   uint32 crc32 of bytes 0..59
//
// Beam record (the same bytes in a file and on the network stream, see radar_driver README):
//     0   4   magic "BEAM"
//     4   4   uint32 record_bytes  (whole record, = 60 + 4·C, C = n_pixels·n_range·n_doppler)
//     8   4   uint32 version (= 1)
//    12   4   uint32 seq
//    16   8   int64 stamp_ns       (dwell centre, host clock)
//    24   8   float64 azimuth_rad  (beam centre, radar frame)
//    32   8   float64 elevation_rad
//    40   4   int32 n_range
//    44   4   int32 n_doppler
//    48   4   int32 n_pixels
//    52   4   uint32 reserved (0)
//    56  4C   float32 power[(pixel·n_range + r)·n_doppler + k], linear power
//  56+4C  4   uint32 crc32 of bytes 0 .. 55+4C
//
// Readers reject, with a message naming file/beam and what is wrong: a wrong magic, an
// unsupported version, dimensions that are out of range or do not match the header, a size that
// does not match the header (truncated or trailing bytes), a checksum mismatch, and NaN, infinite
// or negative power.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "roamer/core/radar_geometry.h"
#include "roamer/core/status.h"

namespace roamer::formats {

constexpr uint32_t kBeamFormatVersion = 1;
constexpr size_t kBeamFileHeaderBytes = 64;
constexpr size_t kBeamRecordOverheadBytes = 60;   ///< record bytes besides the power values
constexpr size_t kBeamRecordPrefixBytes = 8;      ///< magic + record_bytes: enough to frame
constexpr int kBeamMaxDimension = 8192;           ///< per n_range / n_doppler
constexpr int kBeamMaxPixels = 64;
constexpr size_t kBeamMaxRecordBytes = 512u << 20;  ///< refuse larger records (corrupt length)

/// CRC-32 (zlib polynomial); chain by passing the previous value.
uint32_t Crc32(const void* data, size_t n, uint32_t crc = 0);

/// Bytes of one record for the given dimensions (0 if out of range).
size_t BeamRecordBytes(int n_range, int n_doppler, int n_pixels);

/// Appends the record of `beam` to `out` (beam.power must hold n_pixels·n_range·n_doppler).
Status EncodeBeamRecord(const RadarBeam& beam, std::vector<uint8_t>* out);

/// Reads the record length from the first kBeamRecordPrefixBytes bytes (checks magic and bounds).
Status PeekBeamRecordBytes(const uint8_t* prefix, size_t* record_bytes);

/// Decodes exactly one record of `size` bytes; verifies magic, size, version, CRC, finite
/// non-negative power.
Status DecodeBeamRecord(const uint8_t* data, size_t size, RadarBeam* out);

struct BeamFileInfo {
  int n_range = 0;
  int n_doppler = 0;
  int n_pixels = 0;
  uint64_t beam_count = 0;
  double range_res_m = 0.0;
  double doppler_res_mps = 0.0;
};

class BeamFileWriter {
 public:
  BeamFileWriter() = default;
  BeamFileWriter(const BeamFileWriter&) = delete;
  BeamFileWriter& operator=(const BeamFileWriter&) = delete;
  ~BeamFileWriter();  ///< closes (finalising beam_count) if still open

  Status Open(const std::string& path, const RadarWaveform& waveform);
  /// Beam dimensions must match the waveform given to Open.
  Status Write(const RadarBeam& beam);
  /// Writes beam_count into the header and closes the file.
  Status Close();
  uint64_t beams_written() const { return count_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  BeamFileInfo info_;
  uint64_t count_ = 0;
  std::vector<uint8_t> buf_;
};

class BeamFileReader {
 public:
  BeamFileReader() = default;
  BeamFileReader(const BeamFileReader&) = delete;
  BeamFileReader& operator=(const BeamFileReader&) = delete;
  ~BeamFileReader();

  /// Opens and checks the header and that the file size is header + beam_count records.
  Status Open(const std::string& path);
  const BeamFileInfo& info() const { return info_; }
  /// Reads beam `index` (random access: records have a fixed size).
  Status Read(uint64_t index, RadarBeam* out);
  /// The waveform implied by the header (resolutions from the file; pixel layout default 3 × 4
  /// when n_pixels is 12, else 1 row × n_pixels).
  RadarWaveform Waveform() const;

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  BeamFileInfo info_;
  size_t record_bytes_ = 0;
  std::vector<uint8_t> buf_;
};

}  // namespace roamer::formats
