#pragma once
// ROS message definitions as a bag carries them, parsed into a type table that drives the generic
// (de)serialiser (msg_codec.h). Two sources, one grammar:
//   - ROS 2 MCAP: the Schema record's `ros2msg` text, the top type followed by its dependencies,
//     each after a line of '=' and a line "MSG: pkg/Type" (ros2 writes "pkg/msg/Type" too);
//   - ROS 1 bags: the connection's `message_definition`, same layout.
// A line is "TYPE NAME", "TYPE NAME DEFAULT" (ROS 2), or "TYPE NAME=VALUE" (a constant, kept out
// of the wire layout). TYPE may carry an array suffix: "[]" (sequence), "[N]" (fixed), "[<=N]"
// (bounded sequence); strings may be bounded ("string<=N"). Comments start with '#'.
// Names resolve as ROS does: "Header" is std_msgs/Header, an unqualified name is first looked up
// in the referring type's package, then as the only definition with that short name.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "roamer/core/status.h"

namespace roamer::bag {

/// Which wire format a definition is read for: ROS 1 has `time`/`duration` primitives
/// (uint32 sec, uint32 nsec); ROS 2 spells them builtin_interfaces/Time (int32 sec, uint32 nanosec).
enum class Dialect : uint8_t { kRos1 = 0, kRos2 = 1 };

enum class Primitive : uint8_t {
  kNone = 0,  ///< a nested message
  kBool, kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kInt64, kUint64, kFloat32, kFloat64,
  kString,
  kRos1Time,      ///< ROS 1 `time`: uint32 sec, uint32 nsec
  kRos1Duration,  ///< ROS 1 `duration`: int32 sec, int32 nsec
};
/// Size on the wire (and CDR alignment) of a fixed-size primitive; 0 for strings and messages.
size_t PrimitiveSize(Primitive p);

struct FieldDef {
  std::string name;
  Primitive primitive = Primitive::kNone;
  std::string type;          ///< the resolved message type ("pkg/Type") when primitive == kNone
  bool is_array = false;
  bool is_fixed_array = false;
  uint32_t fixed_size = 0;   ///< element count of a fixed array
  uint32_t upper_bound = 0;  ///< bounded sequence: max count (0 = unbounded)
};

struct MessageDef {
  std::string name;  ///< "pkg/Type"
  std::vector<FieldDef> fields;
};

/// A parsed definition: the top type and every type it uses, names resolved.
class MessageSchema {
 public:
  /// Parses the full text of a definition whose top type is `top_type` ("pkg/Type",
  /// "pkg/msg/Type" accepted). Errors name the line and the type.
  static Result<MessageSchema> Parse(const std::string& top_type, const std::string& text, Dialect dialect);

  const std::string& top() const { return top_; }
  Dialect dialect() const { return dialect_; }
  /// The definition of a resolved type name, nullptr if unknown.
  const MessageDef* Find(const std::string& type) const;
  const MessageDef& Top() const { return types_.at(top_); }

 private:
  std::string top_;
  Dialect dialect_ = Dialect::kRos2;
  std::map<std::string, MessageDef> types_;
};

/// "pkg/msg/Type" → "pkg/Type"; other names unchanged.
std::string NormalizeTypeName(const std::string& name);

}  // namespace roamer::bag
