#include "roamer/mcap/writer.h"

#include "roamer/compression/compression.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

#include "bytes.h"
#include "roamer/mcap/format.h"

namespace roamer::mcap {

using internal::ByteWriter;

// ---------------------------------------------------------------------------------------- sinks

Result<std::unique_ptr<FileSink>> FileSink::Create(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    return Result<std::unique_ptr<FileSink>>::Error("cannot create '" + path +
                                                    "': " + std::strerror(errno));
  }
  return Result<std::unique_ptr<FileSink>>::Ok(std::unique_ptr<FileSink>(new FileSink(f, path)));
}

FileSink::~FileSink() {
  if (file_) std::fclose(file_);
}

Status FileSink::Write(const uint8_t* data, size_t size) {
  if (!file_) return Status::Error("'" + path_ + "' is closed");
  if (size > 0 && std::fwrite(data, 1, size, file_) != size)
    return Status::Error("write to '" + path_ + "' failed: " + std::strerror(errno));
  return Status::Ok();
}

Status FileSink::Flush() {
  if (!file_) return Status::Error("'" + path_ + "' is closed");
  if (std::fflush(file_) != 0)
    return Status::Error("flush of '" + path_ + "' failed: " + std::strerror(errno));
  return Status::Ok();
}

Status FileSink::Close() {
  if (!file_) return Status::Ok();
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) return Status::Error("close of '" + path_ + "' failed: " + std::strerror(errno));
  return Status::Ok();
}

Status VectorSink::Write(const uint8_t* data, size_t size) {
  out_->insert(out_->end(), data, data + size);
  return Status::Ok();
}

// --------------------------------------------------------------------------------------- writer

Status WriterOptions::Validate() const {
  if (chunk_size_bytes == 0) return Status::Error("chunk_size_bytes must be > 0");
  if (!compression.empty() && compression != "zstd" && compression != "lz4")
    return Status::Error("compression '" + compression + "': use \"\", \"zstd\" or \"lz4\"");
  return Status::Ok();
}

Result<std::unique_ptr<McapWriter>> McapWriter::Open(std::unique_ptr<ByteSink> sink,
                                                     const WriterOptions& options) {
  using R = Result<std::unique_ptr<McapWriter>>;
  if (!sink) return R::Error("no sink");
  if (Status s = options.Validate(); !s) return R::Error("writer options: " + s.reason);
  std::unique_ptr<McapWriter> w(new McapWriter(std::move(sink), options));
  std::vector<uint8_t> bytes(kMagic, kMagic + kMagicSize);
  ByteWriter b(&bytes);
  const size_t at = b.BeginRecord(static_cast<uint8_t>(Opcode::kHeader));
  b.Str(options.profile);
  b.Str(options.library);
  b.EndRecord(at);
  if (Status s = w->Emit(bytes); !s) return R::Error(s.reason);
  return R::Ok(std::move(w));
}

Result<std::unique_ptr<McapWriter>> McapWriter::OpenFile(const std::string& path,
                                                         const WriterOptions& options) {
  auto sink = FileSink::Create(path);
  if (!sink) return Result<std::unique_ptr<McapWriter>>::Error(sink.reason);
  return Open(std::move(*sink), options);
}

McapWriter::~McapWriter() {
  // A destructor cannot report (the header says so): a caller that needs the error calls Close().
  if (!closed_) static_cast<void>(Close());
}

Status McapWriter::Emit(const std::vector<uint8_t>& bytes) {
  if (Status s = sink_->Write(bytes.data(), bytes.size()); !s) return s;
  // Everything before the DataEnd record is in the data-section CRC (Close() reads it first).
  data_crc_.Update(bytes.data(), bytes.size());
  offset_ += bytes.size();
  return Status::Ok();
}

namespace {

void SerializeSchema(ByteWriter* b, uint16_t id, const std::string& name,
                     const std::string& encoding, const std::string& data) {
  const size_t at = b->BeginRecord(static_cast<uint8_t>(Opcode::kSchema));
  b->U16(id);
  b->Str(name);
  b->Str(encoding);
  b->Str(data);  // uint32-prefixed bytes
  b->EndRecord(at);
}

void SerializeChannel(ByteWriter* b, uint16_t id, uint16_t schema_id, const std::string& topic,
                      const std::string& encoding, const std::map<std::string, std::string>& md) {
  const size_t at = b->BeginRecord(static_cast<uint8_t>(Opcode::kChannel));
  b->U16(id);
  b->U16(schema_id);
  b->Str(topic);
  b->Str(encoding);
  b->StrMap(md);
  b->EndRecord(at);
}

}  // namespace

Result<uint16_t> McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                       const std::string& data) {
  using R = Result<uint16_t>;
  if (closed_) return R::Error("writer is closed");
  for (const auto& s : schemas_)
    if (s.name == name && s.encoding == encoding && s.data == data) return R::Ok(s.id);
  if (schemas_.size() >= std::numeric_limits<uint16_t>::max()) return R::Error("too many schemas");
  if (data.size() > std::numeric_limits<uint32_t>::max()) return R::Error("schema too large");
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back({id, name, encoding, data});
  ByteWriter b(&chunk_records_);
  SerializeSchema(&b, id, name, encoding, data);
  return R::Ok(id);
}

Result<uint16_t> McapWriter::AddChannel(uint16_t schema_id, const std::string& topic,
                                        const std::string& message_encoding,
                                        const std::map<std::string, std::string>& metadata) {
  using R = Result<uint16_t>;
  if (closed_) return R::Error("writer is closed");
  if (schema_id != 0 && schema_id > schemas_.size())
    return R::Error("channel '" + topic + "': unknown schema id " + std::to_string(schema_id));
  if (channels_.size() > std::numeric_limits<uint16_t>::max()) return R::Error("too many channels");
  const auto id = static_cast<uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  channel_message_counts_[id] = 0;
  ByteWriter b(&chunk_records_);
  SerializeChannel(&b, id, schema_id, topic, message_encoding, metadata);
  return R::Ok(id);
}

Status McapWriter::WriteMessage(const OutgoingMessage& m) {
  if (closed_) return Status::Error("writer is closed");
  if (m.channel_id >= channels_.size())
    return Status::Error("unknown channel id " + std::to_string(m.channel_id));
  if (m.size > 0 && m.data == nullptr) return Status::Error("message data is null");
  const uint64_t offset_in_chunk = chunk_records_.size();
  ByteWriter b(&chunk_records_);
  const size_t at = b.BeginRecord(static_cast<uint8_t>(Opcode::kMessage));
  b.U16(m.channel_id);
  b.U32(m.sequence);
  b.U64(m.log_time_ns);
  b.U64(m.publish_time_ns);
  b.Raw(m.data, m.size);
  b.EndRecord(at);
  chunk_message_index_[m.channel_id].emplace_back(m.log_time_ns, offset_in_chunk);
  if (!chunk_has_messages_) {
    chunk_start_time_ = chunk_end_time_ = m.log_time_ns;
    chunk_has_messages_ = true;
  } else {
    chunk_start_time_ = std::min(chunk_start_time_, m.log_time_ns);
    chunk_end_time_ = std::max(chunk_end_time_, m.log_time_ns);
  }
  if (message_count_ == 0) {
    message_start_time_ = message_end_time_ = m.log_time_ns;
  } else {
    message_start_time_ = std::min(message_start_time_, m.log_time_ns);
    message_end_time_ = std::max(message_end_time_, m.log_time_ns);
  }
  ++message_count_;
  ++channel_message_counts_[m.channel_id];
  if (chunk_records_.size() >= options_.chunk_size_bytes) return CloseChunk();
  return Status::Ok();
}

Status McapWriter::CloseChunk() {
  if (chunk_records_.empty()) return Status::Ok();
  ChunkIndexRecord index;
  index.message_start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  index.message_end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  index.chunk_start_offset = offset_;
  index.records_size = chunk_records_.size();

  std::vector<uint8_t> bytes;
  bytes.reserve(chunk_records_.size() + 64);
  ByteWriter b(&bytes);
  const size_t at = b.BeginRecord(static_cast<uint8_t>(Opcode::kChunk));
  b.U64(index.message_start_time);
  b.U64(index.message_end_time);
  b.U64(chunk_records_.size());  // uncompressed_size
  b.U32(ComputeCrc32(chunk_records_.data(), chunk_records_.size()));
  b.Str(options_.compression);
  if (options_.compression.empty()) {
    b.U64(chunk_records_.size());
    b.Raw(chunk_records_.data(), chunk_records_.size());
    index.compressed_size = chunk_records_.size();
  } else {
    std::vector<uint8_t> packed;
    const compression::Codec codec =
        options_.compression == "zstd" ? compression::Codec::kZstd : compression::Codec::kLz4;
    if (Status s = compression::Compress(codec, chunk_records_.data(), chunk_records_.size(), &packed); !s)
      return Status::Error("chunk compression: " + s.reason);
    b.U64(packed.size());
    b.Raw(packed.data(), packed.size());
    index.compressed_size = packed.size();
  }
  b.EndRecord(at);
  index.chunk_length = bytes.size();

  // One MessageIndex per channel that has messages in this chunk, right after the chunk.
  for (const auto& [channel_id, entries] : chunk_message_index_) {
    index.message_index_offsets[channel_id] = offset_ + bytes.size();
    const size_t mi = b.BeginRecord(static_cast<uint8_t>(Opcode::kMessageIndex));
    b.U16(channel_id);
    b.U32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [log_time, offset] : entries) {
      b.U64(log_time);
      b.U64(offset);
    }
    b.EndRecord(mi);
  }
  index.message_index_length = bytes.size() - index.chunk_length;
  if (Status s = Emit(bytes); !s) return s;
  chunk_indexes_.push_back(std::move(index));
  chunk_records_.clear();
  chunk_message_index_.clear();
  chunk_has_messages_ = false;
  return Status::Ok();
}

Status McapWriter::FlushChunk() {
  if (closed_) return Status::Error("writer is closed");
  if (Status s = CloseChunk(); !s) return s;
  return sink_->Flush();
}

Status McapWriter::Close() {
  if (closed_) return Status::Error("writer is already closed");
  closed_ = true;
  if (Status s = CloseChunk(); !s) return s;

  std::vector<uint8_t> bytes;
  ByteWriter b(&bytes);
  size_t at = b.BeginRecord(static_cast<uint8_t>(Opcode::kDataEnd));
  b.U32(data_crc_.Value());
  b.EndRecord(at);

  // Summary section, grouped by opcode (spec: "All records in the summary section MUST be grouped
  // by opcode"); Channels come before Statistics because its channel_message_counts needs them.
  const uint64_t summary_start = offset_ + bytes.size();
  struct Group {
    Opcode opcode;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& body) {
    const uint64_t start = offset_ + bytes.size();
    body();
    const uint64_t end = offset_ + bytes.size();
    if (end > start) groups.push_back({op, start, end - start});
  };
  group(Opcode::kSchema, [&] {
    for (const auto& s : schemas_) SerializeSchema(&b, s.id, s.name, s.encoding, s.data);
  });
  group(Opcode::kChannel, [&] {
    for (const auto& c : channels_)
      SerializeChannel(&b, c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
  });
  group(Opcode::kStatistics, [&] {
    const size_t st = b.BeginRecord(static_cast<uint8_t>(Opcode::kStatistics));
    b.U64(message_count_);
    b.U16(static_cast<uint16_t>(schemas_.size()));
    b.U32(static_cast<uint32_t>(channels_.size()));
    b.U32(0);  // attachments
    b.U32(0);  // metadata
    b.U32(static_cast<uint32_t>(chunk_indexes_.size()));
    b.U64(message_count_ ? message_start_time_ : 0);
    b.U64(message_count_ ? message_end_time_ : 0);
    b.U16U64Map(channel_message_counts_);
    b.EndRecord(st);
  });
  group(Opcode::kChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      const size_t ci = b.BeginRecord(static_cast<uint8_t>(Opcode::kChunkIndex));
      b.U64(c.message_start_time);
      b.U64(c.message_end_time);
      b.U64(c.chunk_start_offset);
      b.U64(c.chunk_length);
      b.U16U64Map(c.message_index_offsets);
      b.U64(c.message_index_length);
      b.Str("");
      b.U64(c.compressed_size);
      b.U64(c.records_size);  // uncompressed_size
      b.EndRecord(ci);
    }
  });
  const uint64_t summary_offset_start = offset_ + bytes.size();
  for (const auto& g : groups) {
    const size_t so = b.BeginRecord(static_cast<uint8_t>(Opcode::kSummaryOffset));
    b.U8(static_cast<uint8_t>(g.opcode));
    b.U64(g.start);
    b.U64(g.length);
    b.EndRecord(so);
  }
  // Footer: the summary CRC covers the summary start through the footer's summary_offset_start.
  // The length is written up front (not patched afterwards) because the CRC covers it.
  b.U8(static_cast<uint8_t>(Opcode::kFooter));
  b.U64(kFooterContentSize);
  b.U64(summary_start);
  b.U64(summary_offset_start);
  const size_t summary_begin_in_bytes = static_cast<size_t>(summary_start - offset_);
  b.U32(ComputeCrc32(bytes.data() + summary_begin_in_bytes, bytes.size() - summary_begin_in_bytes));
  b.Raw(kMagic, kMagicSize);
  if (Status s = Emit(bytes); !s) return s;
  if (Status s = sink_->Flush(); !s) return s;
  return sink_->Close();
}

}  // namespace roamer::mcap
