#include "roamer/formats/beam_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace roamer::formats {

namespace {

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE-754 float/double required");

bool HostIsLittleEndian() {
  const uint32_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

constexpr char kFileMagic[8] = {'R', 'M', 'R', 'B', 'E', 'A', 'M', 'S'};
constexpr char kRecordMagic[4] = {'B', 'E', 'A', 'M'};

// Slicing-by-8 tables for the reflected polynomial 0xEDB88320 (~3 GB/s, vs ~0.4 for bytewise).
struct CrcTables {
  uint32_t t[8][256];
  CrcTables() {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (uint32_t i = 0; i < 256; ++i)
      for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFF];
  }
};
const CrcTables& Tables() {
  static const CrcTables tables;
  return tables;
}

template <typename T>
void Put(std::vector<uint8_t>* out, size_t off, T v) {
  std::memcpy(out->data() + off, &v, sizeof(T));
}
template <typename T>
T Get(const uint8_t* p, size_t off) {
  T v;
  std::memcpy(&v, p + off, sizeof(T));
  return v;
}

bool DimsOk(int nr, int nd, int np) {
  return nr > 0 && nd > 0 && np > 0 && nr <= kBeamMaxDimension && nd <= kBeamMaxDimension &&
         np <= kBeamMaxPixels;
}

}  // namespace

uint32_t Crc32(const void* data, size_t n, uint32_t crc) {
  const CrcTables& T = Tables();
  const uint8_t* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  while (n >= 8) {
    uint32_t lo, hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, p + 4, 4);
    lo ^= crc;
    crc = T.t[7][lo & 0xFF] ^ T.t[6][(lo >> 8) & 0xFF] ^ T.t[5][(lo >> 16) & 0xFF] ^
          T.t[4][lo >> 24] ^ T.t[3][hi & 0xFF] ^ T.t[2][(hi >> 8) & 0xFF] ^
          T.t[1][(hi >> 16) & 0xFF] ^ T.t[0][hi >> 24];
    p += 8;
    n -= 8;
  }
  while (n--) crc = T.t[0][(crc ^ *p++) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

size_t BeamRecordBytes(int n_range, int n_doppler, int n_pixels) {
  if (!DimsOk(n_range, n_doppler, n_pixels)) return 0;
  const size_t bytes = kBeamRecordOverheadBytes + 4 * static_cast<size_t>(n_range) * n_doppler *
                                                      static_cast<size_t>(n_pixels);
  return bytes <= kBeamMaxRecordBytes ? bytes : 0;
}

Status EncodeBeamRecord(const RadarBeam& b, std::vector<uint8_t>* out) {
  if (!HostIsLittleEndian()) return Status::Error("beam records need a little-endian host");
  const size_t bytes = BeamRecordBytes(b.n_range, b.n_doppler, b.n_pixels);
  if (bytes == 0) return Status::Error("beam " + std::to_string(b.seq) + ": dimensions out of range");
  const size_t cells = (bytes - kBeamRecordOverheadBytes) / 4;
  if (b.power.size() != cells)
    return Status::Error("beam " + std::to_string(b.seq) + ": " + std::to_string(b.power.size()) +
                         " power values for " + std::to_string(cells) + " cells");
  const size_t base = out->size();
  out->resize(base + bytes);
  std::vector<uint8_t> hdr(56, 0);
  std::memcpy(hdr.data(), kRecordMagic, 4);
  Put<uint32_t>(&hdr, 4, static_cast<uint32_t>(bytes));
  Put<uint32_t>(&hdr, 8, kBeamFormatVersion);
  Put<uint32_t>(&hdr, 12, b.seq);
  Put<int64_t>(&hdr, 16, b.stamp_ns);
  Put<double>(&hdr, 24, b.azimuth_rad);
  Put<double>(&hdr, 32, b.elevation_rad);
  Put<int32_t>(&hdr, 40, b.n_range);
  Put<int32_t>(&hdr, 44, b.n_doppler);
  Put<int32_t>(&hdr, 48, b.n_pixels);
  Put<uint32_t>(&hdr, 52, 0);
  uint8_t* p = out->data() + base;
  std::memcpy(p, hdr.data(), 56);
  std::memcpy(p + 56, b.power.data(), cells * 4);
  const uint32_t crc = Crc32(p, bytes - 4);
  std::memcpy(p + bytes - 4, &crc, 4);
  return Status::Ok();
}

Status PeekBeamRecordBytes(const uint8_t* prefix, size_t* record_bytes) {
  if (std::memcmp(prefix, kRecordMagic, 4) != 0)
    return Status::Error("beam record: bad magic (expected 'BEAM')");
  const uint32_t n = Get<uint32_t>(prefix, 4);
  if (n < kBeamRecordOverheadBytes + 4 || n > kBeamMaxRecordBytes || (n - kBeamRecordOverheadBytes) % 4)
    return Status::Error("beam record: implausible record_bytes " + std::to_string(n));
  *record_bytes = n;
  return Status::Ok();
}

Status DecodeBeamRecord(const uint8_t* p, size_t size, RadarBeam* out) {
  if (!HostIsLittleEndian()) return Status::Error("beam records need a little-endian host");
  if (size < kBeamRecordOverheadBytes + 4)
    return Status::Error("beam record: " + std::to_string(size) + " bytes is too short");
  size_t declared = 0;
  if (auto s = PeekBeamRecordBytes(p, &declared); !s) return s;
  if (declared != size)
    return Status::Error("beam record: record_bytes " + std::to_string(declared) + " but " +
                         std::to_string(size) + " bytes available (truncated?)");
  const uint32_t version = Get<uint32_t>(p, 8);
  const uint32_t seq = Get<uint32_t>(p, 12);
  const std::string who = "beam " + std::to_string(seq);
  if (version != kBeamFormatVersion)
    return Status::Error(who + ": unsupported record version " + std::to_string(version));
  const uint32_t crc_stored = Get<uint32_t>(p, size - 4);
  const uint32_t crc = Crc32(p, size - 4);
  if (crc != crc_stored) return Status::Error(who + ": checksum mismatch (corrupt record)");
  const int nr = Get<int32_t>(p, 40), nd = Get<int32_t>(p, 44), np = Get<int32_t>(p, 48);
  if (BeamRecordBytes(nr, nd, np) != size)
    return Status::Error(who + ": dimensions " + std::to_string(np) + "x" + std::to_string(nr) +
                         "x" + std::to_string(nd) + " do not match record_bytes " +
                         std::to_string(size));
  const double az = Get<double>(p, 24), el = Get<double>(p, 32);
  if (!std::isfinite(az) || !std::isfinite(el))
    return Status::Error(who + ": azimuth/elevation not finite");
  if (std::abs(az) > M_PI || std::abs(el) > M_PI / 2)
    return Status::Error(who + ": azimuth/elevation outside ±180°/±90°");
  // Host time in ns: positive, so that differences of two stamps cannot overflow int64.
  if (Get<int64_t>(p, 16) <= 0) return Status::Error(who + ": stamp_ns not positive");
  const size_t cells = static_cast<size_t>(nr) * nd * np;
  out->seq = seq;
  out->stamp_ns = Get<int64_t>(p, 16);
  out->azimuth_rad = az;
  out->elevation_rad = el;
  out->n_range = nr;
  out->n_doppler = nd;
  out->n_pixels = np;
  out->power.resize(cells);
  std::memcpy(out->power.data(), p + 56, cells * 4);
  for (size_t i = 0; i < cells; ++i) {
    const float v = out->power[i];
    if (!(v >= 0.0f) || std::isinf(v)) {
      const size_t cpp = static_cast<size_t>(nr) * nd;
      return Status::Error(who + ": pixel " + std::to_string(i / cpp) + " cell (" +
                           std::to_string((i % cpp) / nd) + ", " + std::to_string(i % nd) +
                           ") power " + std::to_string(v) + " is NaN, infinite or negative");
    }
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------

BeamFileWriter::~BeamFileWriter() {
  // A destructor cannot report; a caller that needs to know the file is complete calls Close().
  if (f_) static_cast<void>(Close());
}

Status BeamFileWriter::Open(const std::string& path, const RadarWaveform& wf) {
  if (f_) return Status::Error(path_ + ": writer already open");
  if (!HostIsLittleEndian()) return Status::Error("beam files need a little-endian host");
  if (BeamRecordBytes(wf.n_range, wf.n_doppler, wf.pixels()) == 0)
    return Status::Error(path + ": waveform dimensions out of range");
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) return Status::Error(path + ": cannot open for writing: " + std::strerror(errno));
  path_ = path;
  info_ = BeamFileInfo{wf.n_range, wf.n_doppler, wf.pixels(), 0, wf.range_res_m,
                       wf.doppler_res_mps};
  count_ = 0;
  std::vector<uint8_t> hdr(kBeamFileHeaderBytes, 0);  // beam_count patched at Close
  std::memcpy(hdr.data(), kFileMagic, 8);
  if (std::fwrite(hdr.data(), 1, hdr.size(), f_) != hdr.size())
    return Status::Error(path_ + ": write failed");
  return Status::Ok();
}

Status BeamFileWriter::Write(const RadarBeam& beam) {
  if (!f_) return Status::Error("beam file writer not open");
  if (beam.n_range != info_.n_range || beam.n_doppler != info_.n_doppler ||
      beam.n_pixels != info_.n_pixels)
    return Status::Error(path_ + ": beam " + std::to_string(beam.seq) +
                         " dimensions differ from the file's");
  buf_.clear();
  if (auto s = EncodeBeamRecord(beam, &buf_); !s) return Status::Error(path_ + ": " + s.reason);
  if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
    return Status::Error(path_ + ": write failed: " + std::strerror(errno));
  ++count_;
  return Status::Ok();
}

Status BeamFileWriter::Close() {
  if (!f_) return Status::Ok();
  std::vector<uint8_t> hdr(kBeamFileHeaderBytes, 0);
  std::memcpy(hdr.data(), kFileMagic, 8);
  Put<uint32_t>(&hdr, 8, kBeamFormatVersion);
  Put<uint32_t>(&hdr, 12, static_cast<uint32_t>(kBeamFileHeaderBytes));
  Put<int32_t>(&hdr, 16, info_.n_range);
  Put<int32_t>(&hdr, 20, info_.n_doppler);
  Put<int32_t>(&hdr, 24, info_.n_pixels);
  Put<uint64_t>(&hdr, 32, count_);
  Put<double>(&hdr, 40, info_.range_res_m);
  Put<double>(&hdr, 48, info_.doppler_res_mps);
  Put<uint32_t>(&hdr, 60, Crc32(hdr.data(), 60));
  bool ok = std::fseek(f_, 0, SEEK_SET) == 0 &&
            std::fwrite(hdr.data(), 1, hdr.size(), f_) == hdr.size();
  ok = (std::fclose(f_) == 0) && ok;
  f_ = nullptr;
  return ok ? Status::Ok() : Status::Error(path_ + ": failed to finalise header");
}

// ---------------------------------------------------------------------------------------------

BeamFileReader::~BeamFileReader() {
  if (f_) std::fclose(f_);
}

Status BeamFileReader::Open(const std::string& path) {
  if (f_) {
    std::fclose(f_);
    f_ = nullptr;
  }
  path_ = path;
  if (!HostIsLittleEndian()) return Status::Error("beam files need a little-endian host");
  f_ = std::fopen(path.c_str(), "rb");
  if (!f_) return Status::Error(path + ": cannot open: " + std::strerror(errno));
  uint8_t h[kBeamFileHeaderBytes];
  if (std::fread(h, 1, sizeof(h), f_) != sizeof(h))
    return Status::Error(path + ": shorter than the 64-byte header (truncated or not a beam file)");
  if (std::memcmp(h, kFileMagic, 8) != 0)
    return Status::Error(path + ": bad magic (not a beam file; expected 'RMRBEAMS')");
  const uint32_t version = Get<uint32_t>(h, 8);
  if (version != kBeamFormatVersion)
    return Status::Error(path + ": unsupported beam file version " + std::to_string(version));
  if (Get<uint32_t>(h, 60) != Crc32(h, 60))
    return Status::Error(path + ": header checksum mismatch (corrupt, or writer not closed)");
  if (Get<uint32_t>(h, 12) != kBeamFileHeaderBytes)
    return Status::Error(path + ": unexpected header_bytes " + std::to_string(Get<uint32_t>(h, 12)));
  info_.n_range = Get<int32_t>(h, 16);
  info_.n_doppler = Get<int32_t>(h, 20);
  info_.n_pixels = Get<int32_t>(h, 24);
  info_.beam_count = Get<uint64_t>(h, 32);
  info_.range_res_m = Get<double>(h, 40);
  info_.doppler_res_mps = Get<double>(h, 48);
  record_bytes_ = BeamRecordBytes(info_.n_range, info_.n_doppler, info_.n_pixels);
  if (record_bytes_ == 0)
    return Status::Error(path + ": header dimensions out of range");
  if (!(info_.range_res_m > 0.0) || !(info_.doppler_res_mps > 0.0) || !std::isfinite(info_.range_res_m) ||
      !std::isfinite(info_.doppler_res_mps))
    return Status::Error(path + ": header resolutions must be finite and > 0");
  // Bound the count before multiplying: a corrupt count must not wrap the expected size.
  if (info_.beam_count > (static_cast<uint64_t>(std::numeric_limits<long long>::max()) - kBeamFileHeaderBytes) /
                             record_bytes_)
    return Status::Error(path + ": header beam_count " + std::to_string(info_.beam_count) + " is impossible");
  if (std::fseek(f_, 0, SEEK_END) != 0) return Status::Error(path + ": cannot seek");
  const long size = std::ftell(f_);
  const unsigned long long want =
      kBeamFileHeaderBytes + static_cast<unsigned long long>(info_.beam_count) * record_bytes_;
  if (size < 0 || static_cast<unsigned long long>(size) != want) {
    const unsigned long long have =
        size < 0 ? 0 : (static_cast<unsigned long long>(size) - kBeamFileHeaderBytes) / record_bytes_;
    return Status::Error(path + ": size " + std::to_string(size) + " bytes, header says " +
                         std::to_string(info_.beam_count) + " beams = " + std::to_string(want) +
                         " bytes (" + (static_cast<unsigned long long>(size) < want ? "truncated" : "trailing bytes") +
                         "; " + std::to_string(have) + " whole records present)");
  }
  return Status::Ok();
}

Status BeamFileReader::Read(uint64_t index, RadarBeam* out) {
  if (!f_) return Status::Error("beam file reader not open");
  if (index >= info_.beam_count)
    return Status::Error(path_ + ": beam index " + std::to_string(index) + " out of range (" +
                         std::to_string(info_.beam_count) + " beams)");
  const long long off = static_cast<long long>(kBeamFileHeaderBytes + index * record_bytes_);
  if (fseeko(f_, off, SEEK_SET) != 0) return Status::Error(path_ + ": cannot seek");
  buf_.resize(record_bytes_);
  if (std::fread(buf_.data(), 1, record_bytes_, f_) != record_bytes_)
    return Status::Error(path_ + ": beam " + std::to_string(index) + " truncated");
  if (auto s = DecodeBeamRecord(buf_.data(), buf_.size(), out); !s)
    return Status::Error(path_ + ": record " + std::to_string(index) + ": " + s.reason);
  if (out->n_range != info_.n_range || out->n_doppler != info_.n_doppler ||
      out->n_pixels != info_.n_pixels)
    return Status::Error(path_ + ": record " + std::to_string(index) +
                         " dimensions differ from the header's");
  return Status::Ok();
}

RadarWaveform BeamFileReader::Waveform() const {
  RadarWaveform wf;
  wf.n_range = info_.n_range;
  wf.n_doppler = info_.n_doppler;
  wf.range_res_m = info_.range_res_m;
  wf.doppler_res_mps = info_.doppler_res_mps;
  if (info_.n_pixels != 12) {
    wf.pixel_rows = 1;
    wf.pixel_cols = info_.n_pixels;
  }
  return wf;
}

}  // namespace roamer::formats
