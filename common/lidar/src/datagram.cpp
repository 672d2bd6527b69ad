#include "roamer/lidar/datagram.h"

#include <array>
#include <cmath>
#include <cstring>

namespace roamer::lidar {

const char* ToString(DatagramError e) {
  switch (e) {
    case DatagramError::kNone:
      return "none";
    case DatagramError::kWrongSize:
      return "wrong_size";
    case DatagramError::kBadMagic:
      return "bad_magic";
    case DatagramError::kBadVersion:
      return "bad_version";
    case DatagramError::kUnknownFlags:
      return "unknown_flags";
    case DatagramError::kBadCrc:
      return "bad_crc";
    case DatagramError::kNonFinite:
      return "non_finite";
    case DatagramError::kBadCovariance:
      return "bad_covariance";
    case DatagramError::kBadQuality:
      return "bad_quality";
    case DatagramError::kOutOfRange:
      return "out_of_range";
    case DatagramError::kCount:
      break;
  }
  return "unknown";
}

namespace {

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[i] = c;
  }
  return t;
}

// Explicit little-endian (de)serialisation so the format does not depend on the host.
class Writer {
 public:
  void U16(uint16_t v) { Bytes(v, 2); }
  void U32(uint32_t v) { Bytes(v, 4); }
  void I64(int64_t v) { Bytes(static_cast<uint64_t>(v), 8); }
  void F32(float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    U32(u);
  }
  void F64(double v) {
    uint64_t u;
    std::memcpy(&u, &v, 8);
    Bytes(u, 8);
  }
  std::vector<uint8_t> buf;

 private:
  void Bytes(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) buf.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
};

class Reader {
 public:
  explicit Reader(const uint8_t* d) : d_(d) {}
  uint16_t U16() { return static_cast<uint16_t>(Bytes(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Bytes(4)); }
  int64_t I64() { return static_cast<int64_t>(Bytes(8)); }
  float F32() {
    const uint32_t u = U32();
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  double F64() {
    const uint64_t u = Bytes(8);
    double v;
    std::memcpy(&v, &u, 8);
    return v;
  }

 private:
  uint64_t Bytes(int n) {
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(d_[off_ + i]) << (8 * i);
    off_ += n;
    return v;
  }
  const uint8_t* d_;
  size_t off_ = 0;
};

}  // namespace

uint32_t Crc32(const uint8_t* data, size_t size) {
  static const std::array<uint32_t, 256> table = MakeCrcTable();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<uint8_t> EncodeLidarDatagram(const LidarPoseSample& s) {
  Writer w;
  w.buf.reserve(kDatagramSizeWithCov);
  w.U32(kDatagramMagic);
  w.U16(kDatagramVersion);
  uint16_t flags = 0;
  if (s.has_covariance) flags |= kDatagramFlagCovariance;
  if (s.reset_flag) flags |= kDatagramFlagReset;
  w.U16(flags);
  w.U32(s.seq);
  w.I64(s.stamp_ns);
  for (int i = 0; i < 3; ++i) w.F64(s.p_odom_lidar_m[i]);
  w.F64(s.q_odom_lidar.x());
  w.F64(s.q_odom_lidar.y());
  w.F64(s.q_odom_lidar.z());
  w.F64(s.q_odom_lidar.w());
  w.F32(s.quality);
  if (s.has_covariance)
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) w.F64(s.covariance_lidar(r, c));
  w.U32(Crc32(w.buf.data(), w.buf.size()));
  return std::move(w.buf);
}

DatagramError DecodeLidarDatagram(const uint8_t* data, size_t size, LidarPoseSample* out) {
  if (data == nullptr || (size != kDatagramSizeNoCov && size != kDatagramSizeWithCov))
    return DatagramError::kWrongSize;
  Reader r(data);
  if (r.U32() != kDatagramMagic) return DatagramError::kBadMagic;
  if (r.U16() != kDatagramVersion) return DatagramError::kBadVersion;
  const uint16_t flags = r.U16();
  if (flags & ~(kDatagramFlagCovariance | kDatagramFlagReset)) return DatagramError::kUnknownFlags;
  const bool has_cov = (flags & kDatagramFlagCovariance) != 0;
  if (size != (has_cov ? kDatagramSizeWithCov : kDatagramSizeNoCov))
    return DatagramError::kWrongSize;
  Reader crc_reader(data + size - 4);
  if (crc_reader.U32() != Crc32(data, size - 4)) return DatagramError::kBadCrc;

  LidarPoseSample s;
  s.has_seq = true;
  s.seq = r.U32();
  s.stamp_ns = r.I64();
  for (int i = 0; i < 3; ++i) s.p_odom_lidar_m[i] = r.F64();
  const double qx = r.F64(), qy = r.F64(), qz = r.F64(), qw = r.F64();
  s.q_odom_lidar = Quat(qw, qx, qy, qz);
  s.quality = r.F32();
  s.reset_flag = (flags & kDatagramFlagReset) != 0;
  s.has_covariance = has_cov;
  if (has_cov) {
    for (int i = 0; i < 6; ++i)
      for (int c = 0; c < 6; ++c) s.covariance_lidar(i, c) = r.F64();
  }
  if (!s.p_odom_lidar_m.allFinite() || !s.q_odom_lidar.coeffs().allFinite() ||
      !std::isfinite(s.quality) || (has_cov && !s.covariance_lidar.allFinite()))
    return DatagramError::kNonFinite;
  if (s.quality < 0.0f || s.quality > 1.0f) return DatagramError::kBadQuality;
  // A stamp is host time in ns (positive; differences of two stamps must not overflow), and an
  // odometry origin is where the vehicle started, not 10 000 km away.
  if (s.stamp_ns <= 0 || s.p_odom_lidar_m.cwiseAbs().maxCoeff() > 1e7) return DatagramError::kOutOfRange;
  if (has_cov) {
    const double scale = s.covariance_lidar.cwiseAbs().maxCoeff();
    if ((s.covariance_lidar - s.covariance_lidar.transpose()).cwiseAbs().maxCoeff() >
            1e-9 * std::max(scale, 1e-300) ||
        (s.covariance_lidar.diagonal().array() < 0.0).any())
      return DatagramError::kBadCovariance;
  }
  *out = s;
  return DatagramError::kNone;
}

}  // namespace roamer::lidar
