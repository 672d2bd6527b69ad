#pragma once
// ROS 1 bag files, format version 2.0 (http://wiki.ros.org/Bags/Format/2.0), without ROS.
//   "#ROSBAG V2.0\n" then records: <header_len u32><header><data_len u32><data>; a header is a
//   list of <field_len u32>"name=value" with a one-byte `op`:
//     0x03 bag header (index_pos u64, conn_count u32, chunk_count u32; padded to 4096 bytes)
//     0x05 chunk (compression "none" | "bz2" | "lz4", size u32 = uncompressed bytes), holding
//          0x07 connection (conn u32, topic; data = a header: topic, type, md5sum,
//          message_definition, callerid, latching) and 0x02 message data (conn u32, time u64)
//     0x04 index data after each chunk, and at index_pos the connections and 0x06 chunk infos.
// The reader scans every chunk linearly (it does not trust the index, and reads a bag whose
// index is missing because the recorder died only up to the last complete chunk, saying so);
// every length is checked against what is left before it is used. Times are ROS time
// (uint32 sec, uint32 nsec) as ns.
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "roamer/compression/compression.h"
#include "roamer/core/status.h"

namespace roamer::bag {

struct Ros1Connection {
  uint32_t id = 0;
  std::string topic;
  std::string type;                ///< "pkg/Type"
  std::string md5sum;
  std::string message_definition;  ///< full text with its "MSG:" sub-definitions
  std::string callerid;
};

struct Ros1Message {
  uint32_t conn = 0;
  uint64_t time_ns = 0;     ///< record time (the recorder's receive time)
  const uint8_t* data = nullptr;
  size_t size = 0;
  uint64_t chunk_pos = 0;   ///< file offset of the chunk record holding it
};

class Ros1BagReader {
 public:
  static Result<Ros1BagReader> Open(const std::string& path);
  static Result<Ros1BagReader> FromBytes(std::vector<uint8_t> bytes);

  const std::map<uint32_t, Ros1Connection>& connections() const { return connections_; }
  /// Messages in file order (the caller sorts by time if it needs to).
  const std::vector<Ros1Message>& messages() const { return messages_; }
  uint64_t chunk_count() const { return chunk_count_; }
  /// Compression names seen in the chunks ("none", "bz2", "lz4").
  const std::map<std::string, uint64_t>& compressions() const { return compressions_; }

 private:
  Ros1BagReader() = default;
  friend class Ros1Parser;
  std::shared_ptr<const std::vector<uint8_t>> bytes_;
  std::vector<std::shared_ptr<const std::vector<uint8_t>>> chunks_;
  std::map<uint32_t, Ros1Connection> connections_;
  std::vector<Ros1Message> messages_;
  std::map<std::string, uint64_t> compressions_;
  uint64_t chunk_count_ = 0;
};

struct Ros1WriterOptions {
  compression::Codec compression = compression::Codec::kNone;  ///< none, bz2 or lz4
  uint64_t chunk_size_bytes = 768 * 1024;                       ///< rosbag's default chunk threshold
};

/// Writes an indexed bag rosbag can read: header (rewritten at Close with index_pos and counts),
/// chunks each followed by its index data records, then connections and chunk infos.
class Ros1BagWriter {
 public:
  static Result<std::unique_ptr<Ros1BagWriter>> Open(const std::string& path, const Ros1WriterOptions& o = {});
  ~Ros1BagWriter();
  /// Registers a topic; returns its connection id.
  Result<uint32_t> AddConnection(const std::string& topic, const std::string& type, const std::string& md5sum,
                                 const std::string& message_definition);
  Status Write(uint32_t conn, uint64_t time_ns, const uint8_t* data, size_t size);
  Status Close();

 private:
  Ros1BagWriter() = default;
  Status FlushChunk();
  Status Emit(const std::vector<uint8_t>& b);
  std::FILE* file_ = nullptr;
  std::string path_;
  Ros1WriterOptions options_;
  uint64_t offset_ = 0;
  std::vector<Ros1Connection> conns_;
  std::vector<bool> conn_in_chunk_;
  std::vector<uint8_t> chunk_;
  std::map<uint32_t, std::vector<std::pair<uint64_t, uint32_t>>> chunk_index_;  // conn -> (time, offset)
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  struct ChunkInfo {
    uint64_t pos, start_ns, end_ns;
    std::map<uint32_t, uint32_t> counts;
  };
  std::vector<ChunkInfo> chunk_infos_;
  bool closed_ = false;
};

}  // namespace roamer::bag
