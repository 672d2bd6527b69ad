#include "roamer/dataset/checksum.h"

#include <cstdio>
#include <fstream>
#include <vector>

namespace roamer::dataset {

uint64_t Fnv1a64(const void* data, size_t n, uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

Result<FileDigest> DigestFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<FileDigest>::Error(path + ": cannot open");
  FileDigest d;
  d.fnv1a64 = kFnv1a64Offset;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    d.fnv1a64 = Fnv1a64(buf.data(), static_cast<size_t>(got), d.fnv1a64);
    d.size_bytes += static_cast<uint64_t>(got);
  }
  if (in.bad()) return Result<FileDigest>::Error(path + ": read error");
  return Result<FileDigest>::Ok(d);
}

std::string FormatHex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

bool ParseHex64(const std::string& s, uint64_t* out) {
  if (s.size() != 18 || s[0] != '0' || (s[1] != 'x' && s[1] != 'X')) return false;
  uint64_t v = 0;
  for (size_t i = 2; i < s.size(); ++i) {
    const char c = s[i];
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return false;
    v = (v << 4) | static_cast<uint64_t>(d);
  }
  *out = v;
  return true;
}

}  // namespace roamer::dataset
