#pragma once
// FNV-1a 64-bit checksums of dataset files (offset basis 0xcbf29ce484222325, prime
// 0x100000001b3, over every byte). Not cryptographic: it detects truncation, corruption and
// edits, which is what a dataset manifest is for, with no dependency.
#include <cstddef>
#include <cstdint>
#include <string>

#include "roamer/core/status.h"

namespace roamer::dataset {

constexpr uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;

/// Continues hash `h` over n bytes.
uint64_t Fnv1a64(const void* data, size_t n, uint64_t h = kFnv1a64Offset);

struct FileDigest {
  uint64_t size_bytes = 0;
  uint64_t fnv1a64 = 0;
};
/// Size and checksum of a whole file.
Result<FileDigest> DigestFile(const std::string& path);

/// "0x" followed by 16 lowercase hex digits.
std::string FormatHex64(uint64_t v);
/// Parses FormatHex64 output; false if malformed.
bool ParseHex64(const std::string& s, uint64_t* out);

}  // namespace roamer::dataset
