#pragma once
// Strict MCAP reader (https://mcap.dev/spec, version 0). It scans the whole file linearly and
// checks everything it can: magic at both ends, record lengths against the file size, chunk CRCs,
// the data-section and summary CRCs, that every message refers to a known channel, that the
// summary's Statistics and ChunkIndex records agree with what the data section holds. Any
// violation is an error naming the byte offset and what was expected; nothing is read out of
// bounds. Chunks may be uncompressed, zstd or lz4 (frame format); any other compression is an
// error naming the chunk. Messages of compressed chunks point into a decompressed copy.
//
// With ReaderOptions::recover_truncated a file that simply stops (a recorder that was killed)
// yields the messages of its complete records, and truncated() says so.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "roamer/core/status.h"

namespace roamer::mcap {

struct ReaderOptions {
  /// Accept a file that ends early (no footer, record cut off): keep what was complete.
  bool recover_truncated = false;
  /// Check CRCs that are present (a stored 0 means "not computed" and is never checked).
  bool check_crcs = true;
};

struct SchemaInfo {
  uint16_t id = 0;
  std::string name;      ///< e.g. "roamer::msg::Imu"
  std::string encoding;  ///< e.g. "omgidl"
  std::string data;      ///< schema text (bytes)
};

struct ChannelInfo {
  uint16_t id = 0;
  uint16_t schema_id = 0;  ///< 0 = no schema
  std::string topic;
  std::string message_encoding;  ///< e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

/// One message; `data` points into the reader's buffer and lives as long as the reader.
struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;      ///< receive time at the recorder [ns]
  uint64_t publish_time_ns = 0;  ///< publisher's stamp [ns]
  const uint8_t* data = nullptr;
  size_t size = 0;
  uint64_t file_offset = 0;  ///< offset of the Message record's opcode in the file
};

/// Per-channel listing, as `roamer_mcap info` prints it.
struct TopicSummary {
  uint16_t channel_id = 0;
  std::string topic;
  std::string schema_name;  ///< "" if the channel has no schema
  std::string message_encoding;
  uint64_t message_count = 0;
  uint64_t first_log_time_ns = 0;  ///< 0 if no messages
  uint64_t last_log_time_ns = 0;
};

class McapReader {
 public:
  /// Reads and validates a whole file.
  static Result<McapReader> Open(const std::string& path, const ReaderOptions& options = {});
  /// Validates an in-memory file.
  static Result<McapReader> FromBytes(std::vector<uint8_t> bytes,
                                      const ReaderOptions& options = {});

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<uint16_t, SchemaInfo>& schemas() const { return schemas_; }
  const std::map<uint16_t, ChannelInfo>& channels() const { return channels_; }
  /// All messages, sorted by log time (ties keep file order).
  const std::vector<MessageView>& messages() const { return messages_; }
  /// One entry per channel, by channel id.
  std::vector<TopicSummary> Topics() const;
  /// True when the summary section (indexes, statistics) was present and checked.
  bool has_summary() const { return has_summary_; }
  /// Number of chunk records in the data section.
  uint64_t chunk_count() const { return chunk_count_; }
  /// Only with recover_truncated: the file ended early; truncation_note() says where and why.
  bool truncated() const { return truncated_; }
  const std::string& truncation_note() const { return truncation_note_; }

 private:
  McapReader() = default;
  friend class ReaderImpl;
  std::shared_ptr<const std::vector<uint8_t>> bytes_;
  std::string profile_, library_;
  std::map<uint16_t, SchemaInfo> schemas_;
  std::map<uint16_t, ChannelInfo> channels_;
  std::vector<MessageView> messages_;
  std::vector<std::shared_ptr<const std::vector<uint8_t>>> decompressed_;
  bool has_summary_ = false;
  uint64_t chunk_count_ = 0;
  bool truncated_ = false;
  std::string truncation_note_;
};

}  // namespace roamer::mcap
