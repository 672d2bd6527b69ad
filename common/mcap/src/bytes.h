#pragma once
// Little-endian serialisation helpers shared by the writer and the reader (private header).
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace roamer::mcap::internal {

/// Appends MCAP primitive types to a byte vector.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>* out) : out_(out) {}
  void U8(uint8_t v) { out_->push_back(v); }
  void U16(uint16_t v) { Le(v, 2); }
  void U32(uint32_t v) { Le(v, 4); }
  void U64(uint64_t v) { Le(v, 8); }
  void Raw(const void* data, size_t size) {
    const auto* p = static_cast<const uint8_t*>(data);
    out_->insert(out_->end(), p, p + size);
  }
  /// uint32 length prefix + bytes.
  void Str(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    Raw(s.data(), s.size());
  }
  void StrMap(const std::map<std::string, std::string>& m) {
    uint32_t len = 0;
    for (const auto& [k, v] : m) len += 8 + static_cast<uint32_t>(k.size() + v.size());
    U32(len);
    for (const auto& [k, v] : m) {
      Str(k);
      Str(v);
    }
  }
  void U16U64Map(const std::map<uint16_t, uint64_t>& m) {
    U32(static_cast<uint32_t>(m.size() * 10));
    for (const auto& [k, v] : m) {
      U16(k);
      U64(v);
    }
  }
  /// Starts a record: opcode + placeholder length. Returns the position to pass to EndRecord().
  size_t BeginRecord(uint8_t opcode) {
    U8(opcode);
    const size_t at = out_->size();
    U64(0);
    return at;
  }
  void EndRecord(size_t at) {
    const uint64_t len = out_->size() - at - 8;
    for (int i = 0; i < 8; ++i) (*out_)[at + i] = static_cast<uint8_t>(len >> (8 * i));
  }

 private:
  void Le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_->push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>* out_;
};

/// Bounds-checked reading of MCAP primitive types from [data, data + size). Every getter returns
/// false (and reads nothing) when the field would run past the end.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t pos() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  bool U8(uint8_t* v) { return Le(v, 1); }
  bool U16(uint16_t* v) { return Le(v, 2); }
  bool U32(uint32_t* v) { return Le(v, 4); }
  bool U64(uint64_t* v) { return Le(v, 8); }
  bool Str(std::string* s) {
    uint32_t n = 0;
    const size_t start = pos_;
    if (!U32(&n) || n > remaining()) {
      pos_ = start;
      return false;
    }
    s->assign(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return true;
  }
  /// A uint32-prefixed region; returns a reader over it and skips it here.
  bool Region(ByteReader* sub) {
    uint32_t n = 0;
    const size_t start = pos_;
    if (!U32(&n) || n > remaining()) {
      pos_ = start;
      return false;
    }
    *sub = ByteReader(data_ + pos_, n);
    pos_ += n;
    return true;
  }
  bool Skip(size_t n) {
    if (n > remaining()) return false;
    pos_ += n;
    return true;
  }
  const uint8_t* here() const { return data_ + pos_; }

 private:
  template <typename T>
  bool Le(T* v, int n) {
    if (remaining() < static_cast<size_t>(n)) return false;
    uint64_t x = 0;
    for (int i = 0; i < n; ++i) x |= static_cast<uint64_t>(data_[pos_ + i]) << (8 * i);
    *v = static_cast<T>(x);
    pos_ += n;
    return true;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace roamer::mcap::internal
