#pragma once
// One interface over the two recording formats a ROS user has, without ROS installed:
//   - ROS 1 bag v2.0 (ros1_bag.h): definitions from each connection's message_definition,
//     ROS 1 serialisation;
//   - ROS 2 MCAP (roamer/mcap/reader.h): `ros2msg` schemas, `cdr` message encoding.
// The format is told by the file's first bytes. Each topic's definition is parsed once; a message
// is decoded on demand (bag::DecodeMessage), so a caller pays only for the topics it reads.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "roamer/bag/msg_codec.h"
#include "roamer/bag/msg_definition.h"
#include "roamer/core/status.h"

namespace roamer::bag {

enum class BagFormat : uint8_t { kRos1Bag = 0, kMcapRos2 = 1 };
const char* ToString(BagFormat f);

struct BagTopic {
  std::string name;
  std::string type;  ///< normalised "pkg/Type"
  uint64_t message_count = 0;
  /// Parsed definition; nullptr with `schema_error` set when the topic's definition is unusable
  /// (only an error once someone reads that topic).
  std::shared_ptr<const MessageSchema> schema;
  std::string schema_error;
};

struct BagMessage {
  size_t topic = 0;            ///< index into BagFile::topics()
  uint64_t index = 0;          ///< 0-based position of this message on its topic
  uint64_t log_time_ns = 0;    ///< recorder receive time
  const uint8_t* data = nullptr;
  size_t size = 0;
};

class BagFile {
 public:
  static Result<BagFile> Open(const std::string& path);
  BagFormat format() const { return format_; }
  const std::vector<BagTopic>& topics() const { return topics_; }
  /// Index of a topic by name, -1 if absent.
  int FindTopic(const std::string& name) const;
  /// All messages ordered by log time (ties keep file order).
  const std::vector<BagMessage>& messages() const { return messages_; }
  /// Decodes one message; the error names topic and message index.
  Result<Value> Decode(const BagMessage& m) const;
  /// Chunk compressions seen ("none", "bz2", "lz4", "zstd") with counts.
  const std::map<std::string, uint64_t>& compressions() const { return compressions_; }

 private:
  BagFormat format_ = BagFormat::kRos1Bag;
  std::vector<BagTopic> topics_;
  std::vector<BagMessage> messages_;
  std::map<std::string, uint64_t> compressions_;
  std::shared_ptr<const void> keep_;  // the underlying reader (owns the bytes messages point to)
};

/// Writes either format through the generic encoder, from the standard definitions
/// (ros_types.h): what the exporter and the tests use.
class BagWriter {
 public:
  struct Options {
    BagFormat format = BagFormat::kMcapRos2;
    /// ROS 1: "none" | "bz2" | "lz4"; MCAP: "none" | "zstd" | "lz4".
    std::string compression = "none";
  };
  static Result<std::unique_ptr<BagWriter>> Open(const std::string& path, const Options& o);
  virtual ~BagWriter() = default;
  /// Registers a topic of a standard type; returns its id.
  virtual Result<int> AddTopic(const std::string& topic, const std::string& type) = 0;
  /// Encodes and appends; log time = the recorder's time [ns].
  virtual Status Write(int topic, uint64_t log_time_ns, const Value& msg) = 0;
  virtual Status Close() = 0;
  Dialect dialect() const { return dialect_; }

 protected:
  Dialect dialect_ = Dialect::kRos2;
};

}  // namespace roamer::bag
