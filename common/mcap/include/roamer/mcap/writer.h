#pragma once
// MCAP writer (https://mcap.dev/spec, version 0), chunks uncompressed or zstd/lz4, fully indexed:
//   Magic Header [Chunk MessageIndex*]* DataEnd
//   Summary{Schema* Channel* Statistics ChunkIndex*} SummaryOffset* Footer Magic
// Schema and Channel records are written into the chunk open when they are added, and copied into
// the summary so that indexed readers (Foxglove, the official libraries) find them from the
// footer. CRCs: each chunk's records, the data section (file start up to the DataEnd record, as the
// reference readers compute it) and the summary (summary start through the footer's
// summary_offset_start field).
// Not thread-safe: the caller serialises calls (the recorder holds one mutex).
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "roamer/core/status.h"
#include "roamer/mcap/crc32.h"

namespace roamer::mcap {

/// Where the bytes go. The writer only appends.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual Status Write(const uint8_t* data, size_t size) = 0;
  /// Makes written bytes durable enough to survive a crash of this process.
  virtual Status Flush() = 0;
  virtual Status Close() = 0;
};

/// Appends to a file opened (and truncated) by Create().
class FileSink : public ByteSink {
 public:
  static Result<std::unique_ptr<FileSink>> Create(const std::string& path);
  ~FileSink() override;
  Status Write(const uint8_t* data, size_t size) override;
  Status Flush() override;
  Status Close() override;

 private:
  explicit FileSink(std::FILE* f, std::string path) : file_(f), path_(std::move(path)) {}
  std::FILE* file_ = nullptr;
  std::string path_;
};

/// Keeps everything in memory (tests, small in-process recordings).
class VectorSink : public ByteSink {
 public:
  explicit VectorSink(std::vector<uint8_t>* out) : out_(out) {}
  Status Write(const uint8_t* data, size_t size) override;
  Status Flush() override { return Status::Ok(); }
  Status Close() override { return Status::Ok(); }

 private:
  std::vector<uint8_t>* out_;
};

struct WriterOptions {
  /// Header profile. "" = no well-known profile: our channels are plain DDS topics with omgidl
  /// schemas, not ROS 2 ones (the "ros2" profile would promise ros2msg/ros2idl schemas).
  std::string profile;
  /// Header library field: writer name and version, for debugging.
  std::string library = "roamer_mcap 0.1";
  /// A chunk is closed once its records reach this size [bytes].
  uint64_t chunk_size_bytes = 1024 * 1024;
  /// Chunk compression: "" (none), "zstd" or "lz4" (LZ4 frame), the names the spec registers.
  std::string compression;
  Status Validate() const;
};

/// One message as handed to WriteMessage().
struct OutgoingMessage {
  uint16_t channel_id = 0;
  /// Publisher sequence number (the DDS header seq).
  uint32_t sequence = 0;
  /// Time the recorder received the message [ns since epoch, host clock].
  uint64_t log_time_ns = 0;
  /// Time the message was stamped by its publisher [ns since epoch]; log time if unknown.
  uint64_t publish_time_ns = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

class McapWriter {
 public:
  /// Writes magic and Header to `sink`. Fails on invalid options or a sink error.
  static Result<std::unique_ptr<McapWriter>> Open(std::unique_ptr<ByteSink> sink,
                                                  const WriterOptions& options = {});
  /// Convenience: Open(FileSink::Create(path)).
  static Result<std::unique_ptr<McapWriter>> OpenFile(const std::string& path,
                                                      const WriterOptions& options = {});
  /// Closes the file if the caller did not (errors are then lost: call Close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema (e.g. name "roamer::msg::Imu", encoding "omgidl", data = IDL text).
  /// Returns its id (1, 2, ...). Adding an identical schema again returns the same id.
  Result<uint16_t> AddSchema(const std::string& name, const std::string& encoding,
                             const std::string& data);
  /// Registers a channel on `topic` (schema_id 0 = no schema). Returns its id (0, 1, ...).
  Result<uint16_t> AddChannel(uint16_t schema_id, const std::string& topic,
                              const std::string& message_encoding,
                              const std::map<std::string, std::string>& metadata = {});
  /// Appends one message to the open chunk; closes the chunk when it is full.
  Status WriteMessage(const OutgoingMessage& message);
  /// Closes the open chunk now (if it holds anything) and flushes the sink, so that a crash
  /// later loses at most what came after this call.
  Status FlushChunk();
  /// Writes the last chunk, DataEnd, summary, summary offsets, footer and magic; closes the sink.
  /// Further calls fail.
  Status Close();

  uint64_t message_count() const { return message_count_; }
  /// Bytes handed to the sink so far.
  uint64_t bytes_written() const { return offset_; }

 private:
  struct SchemaRecord {
    uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRecord {
    uint16_t id;
    uint16_t schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndexRecord {
    uint64_t message_start_time = 0, message_end_time = 0;
    uint64_t chunk_start_offset = 0, chunk_length = 0;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length = 0;
    uint64_t records_size = 0;
    uint64_t compressed_size = 0;
  };

  McapWriter(std::unique_ptr<ByteSink> sink, WriterOptions options)
      : sink_(std::move(sink)), options_(std::move(options)) {}
  Status Emit(const std::vector<uint8_t>& bytes);
  Status CloseChunk();

  std::unique_ptr<ByteSink> sink_;
  WriterOptions options_;
  bool closed_ = false;
  uint64_t offset_ = 0;
  // Data-section CRC, from the first magic byte to the DataEnd record.
  Crc32 data_crc_;
  std::vector<SchemaRecord> schemas_;
  std::vector<ChannelRecord> channels_;
  std::map<uint16_t, uint64_t> channel_message_counts_;
  uint64_t message_count_ = 0;
  uint64_t message_start_time_ = 0, message_end_time_ = 0;
  std::vector<ChunkIndexRecord> chunk_indexes_;
  // The open chunk: serialised records, and per channel (log_time, offset in records).
  std::vector<uint8_t> chunk_records_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;
  uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
};

}  // namespace roamer::mcap
