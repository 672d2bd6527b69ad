#pragma once
// A generic ROS message (de)serialiser driven by a parsed MessageSchema: no per-type code and no
// byte offsets. Two wire formats:
//   - ROS 1: little-endian, packed (no alignment); string = uint32 length + bytes; a sequence =
//     uint32 count + elements; a fixed array = elements only; time/duration = 2 × 32 bit.
//   - ROS 2 CDR (XCDR1 as rmw_fastrtps writes it): a 4-byte encapsulation header (0x00 0x01 =
//     little-endian CDR; 0x00 0x00 big-endian is refused) then the fields, each primitive aligned to
//     its own size (at most 8) counted from the byte after the header; string = uint32 length
//     including the terminating NUL + bytes + NUL; a sequence = uint32 count + elements.
// Every length and count is checked against the bytes left before anything is allocated, so a
// corrupt message is an error, never an overread or a huge allocation.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "roamer/bag/msg_definition.h"
#include "roamer/core/status.h"

namespace roamer::bag {

/// A decoded message field. uint8/int8 arrays are kept as one byte string (PointCloud2.data).
struct Value {
  enum class Kind : uint8_t { kBool, kInt, kUint, kFloat, kString, kBytes, kArray, kStruct };
  Kind kind = Kind::kStruct;
  int64_t i = 0;     ///< kInt (also ROS 1 time/duration are structs {sec, nsec})
  uint64_t u = 0;    ///< kUint, kBool
  double f = 0.0;    ///< kFloat
  std::string s;     ///< kString, kBytes
  std::vector<Value> items;                          ///< kArray
  std::vector<std::pair<std::string, Value>> fields; ///< kStruct, in definition order

  /// A field by dotted path ("header.stamp.sec"), nullptr if absent.
  const Value* Get(const std::string& path) const;
  /// Numeric value of a scalar (bool, int, uint, float) as double; false otherwise.
  bool AsDouble(double* out) const;
  bool AsInt(int64_t* out) const;

  static Value Float(double v) { Value x; x.kind = Kind::kFloat; x.f = v; return x; }
  static Value Int(int64_t v) { Value x; x.kind = Kind::kInt; x.i = v; return x; }
  static Value Uint(uint64_t v) { Value x; x.kind = Kind::kUint; x.u = v; return x; }
  static Value Bool(bool v) { Value x; x.kind = Kind::kBool; x.u = v; return x; }
  static Value Str(std::string v) { Value x; x.kind = Kind::kString; x.s = std::move(v); return x; }
  static Value Bytes(std::string v) { Value x; x.kind = Kind::kBytes; x.s = std::move(v); return x; }
  static Value Array(std::vector<Value> v) { Value x; x.kind = Kind::kArray; x.items = std::move(v); return x; }
  static Value Struct() { return Value{}; }
  /// Appends a field to a struct; returns *this for chaining.
  Value& Set(const std::string& name, Value v);
};

enum class WireFormat : uint8_t { kRos1 = 0, kCdr = 1 };

/// Decodes a whole message of the schema's top type. Trailing bytes are allowed only in CDR
/// (up to 3 bytes of padding); anything else that does not fit is an error naming the field.
Result<Value> DecodeMessage(const MessageSchema& schema, WireFormat wire, const uint8_t* data, size_t size);
/// Encodes `v` (fields by name, in definition order; a missing field is written as zero/empty).
/// Wrong kinds or fixed arrays of the wrong length are errors naming the field.
Status EncodeMessage(const MessageSchema& schema, WireFormat wire, const Value& v, std::vector<uint8_t>* out);

}  // namespace roamer::bag
