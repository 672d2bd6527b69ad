#include "roamer/compression/compression.h"

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <climits>
#include <cstring>

namespace roamer::compression {

namespace {
// Upper limit for one block: a container claiming more is corrupt or hostile.
constexpr uint64_t kMaxBlockBytes = uint64_t{1} << 32;
}  // namespace

const char* ToString(Codec c) {
  switch (c) {
    case Codec::kNone: return "none";
    case Codec::kZstd: return "zstd";
    case Codec::kLz4: return "lz4";
    case Codec::kBz2: return "bz2";
  }
  return "?";
}

Status Decompress(Codec codec, const uint8_t* data, size_t size, uint64_t expected_size, std::vector<uint8_t>* out) {
  if (expected_size > kMaxBlockBytes)
    return Status::Error("uncompressed size " + std::to_string(expected_size) + " above the 4 GiB block limit");
  out->assign(expected_size, 0);
  switch (codec) {
    case Codec::kNone:
      if (size != expected_size) return Status::Error("stored block size differs from the declared size");
      if (size) out->assign(data, data + size);
      return Status::Ok();
    case Codec::kZstd: {
      const size_t n = ZSTD_decompress(out->data(), out->size(), data, size);
      if (ZSTD_isError(n)) return Status::Error(std::string("zstd: ") + ZSTD_getErrorName(n));
      if (n != expected_size)
        return Status::Error("zstd: decompressed to " + std::to_string(n) + " bytes, expected " + std::to_string(expected_size));
      return Status::Ok();
    }
    case Codec::kLz4: {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return Status::Error("lz4: no context");
      size_t in_pos = 0, out_pos = 0;
      size_t hint = 1;
      while (hint != 0 && in_pos < size) {
        size_t in_n = size - in_pos, out_n = out->size() - out_pos;
        hint = LZ4F_decompress(ctx, out->data() + out_pos, &out_n, data + in_pos, &in_n, nullptr);
        if (LZ4F_isError(hint)) {
          const std::string why = LZ4F_getErrorName(hint);
          LZ4F_freeDecompressionContext(ctx);
          return Status::Error("lz4: " + why);
        }
        in_pos += in_n;
        out_pos += out_n;
        if (in_n == 0 && out_n == 0) break;  // no progress: output full or input exhausted
      }
      LZ4F_freeDecompressionContext(ctx);
      if (hint != 0) return Status::Error("lz4: frame incomplete (truncated chunk?) or larger than declared");
      if (out_pos != expected_size)
        return Status::Error("lz4: decompressed to " + std::to_string(out_pos) + " bytes, expected " + std::to_string(expected_size));
      return Status::Ok();
    }
    case Codec::kBz2: {
      if (size > UINT_MAX || expected_size > UINT_MAX) return Status::Error("bz2: block too large");
      unsigned int n = static_cast<unsigned int>(expected_size);
      // Room for one extra byte detects a stream that decompresses to more than declared.
      out->resize(expected_size + 1);
      n = static_cast<unsigned int>(out->size());
      const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out->data()), &n,
                                                const_cast<char*>(reinterpret_cast<const char*>(data)),
                                                static_cast<unsigned int>(size), 0, 0);
      if (rc != BZ_OK) return Status::Error("bz2: error " + std::to_string(rc) + (rc == BZ_UNEXPECTED_EOF ? " (truncated)" : ""));
      if (n != expected_size)
        return Status::Error("bz2: decompressed to " + std::to_string(n) + " bytes, expected " + std::to_string(expected_size));
      out->resize(expected_size);
      return Status::Ok();
    }
  }
  return Status::Error("unknown codec");
}

Status Compress(Codec codec, const uint8_t* data, size_t size, std::vector<uint8_t>* out) {
  switch (codec) {
    case Codec::kNone:
      out->assign(data, data + size);
      return Status::Ok();
    case Codec::kZstd: {
      out->resize(ZSTD_compressBound(size));
      const size_t n = ZSTD_compress(out->data(), out->size(), data, size, 3);
      if (ZSTD_isError(n)) return Status::Error(std::string("zstd: ") + ZSTD_getErrorName(n));
      out->resize(n);
      return Status::Ok();
    }
    case Codec::kLz4: {
      // The frame roslz4 (ROS 1 bags) writes and can read back: independent 1 MB blocks and a
      // content checksum. Any LZ4 frame reader (MCAP's) accepts it too.
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof prefs);
      prefs.frameInfo.blockSizeID = LZ4F_max1MB;
      prefs.frameInfo.blockMode = LZ4F_blockIndependent;
      prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
      out->resize(LZ4F_compressFrameBound(size, &prefs));
      const size_t n = LZ4F_compressFrame(out->data(), out->size(), data, size, &prefs);
      if (LZ4F_isError(n)) return Status::Error(std::string("lz4: ") + LZ4F_getErrorName(n));
      out->resize(n);
      return Status::Ok();
    }
    case Codec::kBz2: {
      if (size > UINT_MAX / 2) return Status::Error("bz2: block too large");
      unsigned int n = static_cast<unsigned int>(size + size / 100 + 601);
      out->resize(n);
      const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out->data()), &n,
                                              const_cast<char*>(reinterpret_cast<const char*>(data)),
                                              static_cast<unsigned int>(size), 9, 0, 0);
      if (rc != BZ_OK) return Status::Error("bz2: error " + std::to_string(rc));
      out->resize(n);
      return Status::Ok();
    }
  }
  return Status::Error("unknown codec");
}

}  // namespace roamer::compression
