#include "roamer/mcap/reader.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>

#include "bytes.h"
#include "roamer/compression/compression.h"
#include "roamer/mcap/crc32.h"
#include "roamer/mcap/format.h"

namespace roamer::mcap {

using internal::ByteReader;

namespace {

std::string At(uint64_t offset) { return "offset " + std::to_string(offset); }

bool IsSummaryOnly(uint8_t op) {
  switch (static_cast<Opcode>(op)) {
    case Opcode::kChunkIndex:
    case Opcode::kAttachmentIndex:
    case Opcode::kStatistics:
    case Opcode::kMetadataIndex:
    case Opcode::kSummaryOffset:
      return true;
    default:
      return false;
  }
}

// Opcodes this version of the spec does not define: reserved for later versions (0x10..0x7F) or
// for applications (0x80..0xFF). Readers skip them; 0x00 is never valid.
bool IsUnknown(uint8_t op) { return op >= 0x10; }

}  // namespace

// Parses one file into a McapReader. Each Parse* returns false after setting the error.
class ReaderImpl {
 public:
  ReaderImpl(McapReader* out, const ReaderOptions& options)
      : out_(out), options_(options), data_(out->bytes_->data()), size_(out->bytes_->size()) {}

  Status Run();

 private:
  // A record located in the file or in a chunk: opcode, where it starts (absolute, opcode byte),
  // its content.
  struct Record {
    uint8_t opcode = 0;
    uint64_t pos = 0;
    const uint8_t* content = nullptr;
    uint64_t length = 0;
  };
  enum class Failure { kNone, kTruncated, kCorrupt };

  bool Fail(Failure kind, std::string why) {
    failure_ = kind;
    error_ = std::move(why);
    return false;
  }
  bool Corrupt(std::string why) { return Fail(Failure::kCorrupt, std::move(why)); }
  bool FieldError(const Record& r, const char* field) {
    return Corrupt(OpcodeName(r.opcode) + " record at " + At(r.pos) + ": field '" + field +
                   "' runs past the end of the record (content length " + std::to_string(r.length) +
                   ")");
  }

  bool ReadFileRecord(uint64_t pos, Record* r);
  bool ParseHeader(const Record& r);
  bool ParseSchema(const Record& r);
  bool ParseChannel(const Record& r);
  bool ParseMessage(const Record& r, uint64_t data_offset_base);
  bool ParseChunk(const Record& r);
  bool ParseMessageIndex(const Record& r);
  bool ParseDataEnd(const Record& r);
  bool ParseStatistics(const Record& r);
  bool ParseChunkIndex(const Record& r);
  bool ParseSummaryOffset(const Record& r);
  bool ParseFooter(const Record& r);
  bool CheckClosingMagic(uint64_t pos);
  Status Finish();

  McapReader* out_;
  ReaderOptions options_;
  const uint8_t* data_;
  uint64_t size_;
  Failure failure_ = Failure::kNone;
  std::string error_;

  // Chunks seen: start offset -> record length (opcode and prefix included).
  std::map<uint64_t, uint64_t> chunks_;
  // Message records of the last chunk, per channel: chunk-relative offset -> log time. The
  // MessageIndex records after it must list exactly these.
  std::map<uint16_t, std::map<uint64_t, uint64_t>> last_chunk_messages_;
  std::set<uint16_t> last_chunk_indexed_;
  bool after_chunk_ = false;
  // MessageIndex records seen: offset -> channel id.
  std::map<uint64_t, uint16_t> message_indexes_;
  uint64_t summary_start_ = 0;  // 0 if the summary section is empty
  uint64_t first_summary_offset_ = 0;
  bool summary_offsets_started_ = false;
  uint64_t chunk_index_count_ = 0;
  std::vector<std::pair<uint64_t, uint64_t>> summary_groups_;  // (start, length)
  uint64_t footer_pos_ = 0;
};

bool ReaderImpl::ReadFileRecord(uint64_t pos, Record* r) {
  if (size_ - pos < kRecordPrefixSize) {
    return Fail(Failure::kTruncated, "file ends inside the record header at " + At(pos) +
                                         " (file size " + std::to_string(size_) +
                                         "): truncated file");
  }
  r->opcode = data_[pos];
  r->pos = pos;
  r->length = 0;
  for (int i = 0; i < 8; ++i) r->length |= static_cast<uint64_t>(data_[pos + 1 + i]) << (8 * i);
  const uint64_t available = size_ - pos - kRecordPrefixSize;
  if (r->length > available) {
    return Fail(Failure::kTruncated,
                OpcodeName(r->opcode) + " record at " + At(pos) + " has length " +
                    std::to_string(r->length) + " but only " + std::to_string(available) +
                    " bytes follow before the end of the file: truncated file (or a corrupt "
                    "length field)");
  }
  r->content = data_ + pos + kRecordPrefixSize;
  return true;
}

bool ReaderImpl::ParseHeader(const Record& r) {
  ByteReader b(r.content, r.length);
  if (!b.Str(&out_->profile_)) return FieldError(r, "profile");
  if (!b.Str(&out_->library_)) return FieldError(r, "library");
  return true;
}

bool ReaderImpl::ParseSchema(const Record& r) {
  ByteReader b(r.content, r.length);
  SchemaInfo s;
  if (!b.U16(&s.id)) return FieldError(r, "id");
  if (!b.Str(&s.name)) return FieldError(r, "name");
  if (!b.Str(&s.encoding)) return FieldError(r, "encoding");
  if (!b.Str(&s.data)) return FieldError(r, "data");
  if (s.id == 0)
    return true;  // spec: "A Schema record with an id of zero is invalid and should be ignored"
  auto it = out_->schemas_.find(s.id);
  if (it != out_->schemas_.end()) {
    const SchemaInfo& o = it->second;
    if (o.name != s.name || o.encoding != s.encoding || o.data != s.data)
      return Corrupt("Schema record at " + At(r.pos) + " redefines schema id " +
                     std::to_string(s.id) + " differently");
    return true;
  }
  out_->schemas_[s.id] = std::move(s);
  return true;
}

bool ReaderImpl::ParseChannel(const Record& r) {
  ByteReader b(r.content, r.length);
  ChannelInfo c;
  if (!b.U16(&c.id)) return FieldError(r, "id");
  if (!b.U16(&c.schema_id)) return FieldError(r, "schema_id");
  if (!b.Str(&c.topic)) return FieldError(r, "topic");
  if (!b.Str(&c.message_encoding)) return FieldError(r, "message_encoding");
  ByteReader m(nullptr, 0);
  if (!b.Region(&m)) return FieldError(r, "metadata");
  while (m.remaining() > 0) {
    std::string k, v;
    if (!m.Str(&k) || !m.Str(&v)) return FieldError(r, "metadata entry");
    c.metadata[k] = v;
  }
  if (c.schema_id != 0 && out_->schemas_.count(c.schema_id) == 0)
    return Corrupt("Channel record at " + At(r.pos) + " (topic '" + c.topic +
                   "') refers to schema id " + std::to_string(c.schema_id) +
                   ", which no earlier Schema record defines");
  auto it = out_->channels_.find(c.id);
  if (it != out_->channels_.end()) {
    const ChannelInfo& o = it->second;
    if (o.schema_id != c.schema_id || o.topic != c.topic ||
        o.message_encoding != c.message_encoding || o.metadata != c.metadata)
      return Corrupt("Channel record at " + At(r.pos) + " redefines channel id " +
                     std::to_string(c.id) + " differently");
    return true;
  }
  out_->channels_[c.id] = std::move(c);
  return true;
}

bool ReaderImpl::ParseMessage(const Record& r, uint64_t chunk_records_pos) {
  ByteReader b(r.content, r.length);
  MessageView m;
  if (!b.U16(&m.channel_id)) return FieldError(r, "channel_id");
  if (!b.U32(&m.sequence)) return FieldError(r, "sequence");
  if (!b.U64(&m.log_time_ns)) return FieldError(r, "log_time");
  if (!b.U64(&m.publish_time_ns)) return FieldError(r, "publish_time");
  if (out_->channels_.count(m.channel_id) == 0)
    return Corrupt("Message record at " + At(r.pos) + " refers to channel id " +
                   std::to_string(m.channel_id) + ", which no earlier Channel record defines");
  m.data = b.here();
  m.size = b.remaining();
  m.file_offset = r.pos;
  if (chunk_records_pos != 0)
    last_chunk_messages_[m.channel_id][r.pos - chunk_records_pos] = m.log_time_ns;
  out_->messages_.push_back(m);
  return true;
}

bool ReaderImpl::ParseChunk(const Record& r) {
  ByteReader b(r.content, r.length);
  uint64_t start_time = 0, end_time = 0, uncompressed_size = 0, records_size = 0;
  uint32_t crc = 0;
  std::string compression;
  if (!b.U64(&start_time)) return FieldError(r, "message_start_time");
  if (!b.U64(&end_time)) return FieldError(r, "message_end_time");
  if (!b.U64(&uncompressed_size)) return FieldError(r, "uncompressed_size");
  if (!b.U32(&crc)) return FieldError(r, "uncompressed_crc");
  if (!b.Str(&compression)) return FieldError(r, "compression");
  if (!b.U64(&records_size) || records_size > b.remaining()) return FieldError(r, "records");
  const uint8_t* records = b.here();
  const uint64_t records_pos = static_cast<uint64_t>(records - data_);
  if (!compression.empty()) {
    // Records of a compressed chunk live in a buffer of their own; positions inside it are
    // reported as records_pos + offset in the uncompressed records (not file offsets).
    compression::Codec codec;
    if (compression == "zstd") codec = compression::Codec::kZstd;
    else if (compression == "lz4") codec = compression::Codec::kLz4;
    else
      return Corrupt("Chunk at " + At(r.pos) + " uses compression '" + compression +
                     "', which this reader does not know (MCAP registers \"\", \"zstd\", \"lz4\")");
    auto buf = std::make_shared<std::vector<uint8_t>>();
    if (Status s = compression::Decompress(codec, records, records_size, uncompressed_size, buf.get()); !s)
      return Corrupt("Chunk at " + At(r.pos) + " (" + compression + "): " + s.reason);
    out_->decompressed_.push_back(buf);
    records = buf->data();
    records_size = buf->size();
  } else if (records_size != uncompressed_size) {
    return Corrupt("Chunk at " + At(r.pos) + ": uncompressed_size " +
                   std::to_string(uncompressed_size) + " differs from the records length " +
                   std::to_string(records_size));
  }
  if (options_.check_crcs && crc != 0) {
    const uint32_t actual = ComputeCrc32(records, records_size);
    if (actual != crc)
      return Corrupt("Chunk at " + At(r.pos) + ": CRC mismatch (stored " + std::to_string(crc) +
                     ", computed " + std::to_string(actual) + "): corrupt chunk");
  }
  last_chunk_messages_.clear();
  last_chunk_indexed_.clear();
  const size_t first_message = out_->messages_.size();
  uint64_t pos = 0;
  while (pos < records_size) {
    const uint64_t abs = records_pos + pos;
    if (records_size - pos < kRecordPrefixSize)
      return Corrupt("Chunk at " + At(r.pos) + ": record at " + At(abs) +
                     " is cut off by the end of the chunk");
    Record in;
    in.opcode = records[pos];
    in.pos = abs;
    for (int i = 0; i < 8; ++i) in.length |= static_cast<uint64_t>(records[pos + 1 + i]) << (8 * i);
    if (in.length > records_size - pos - kRecordPrefixSize)
      return Corrupt("Chunk at " + At(r.pos) + ": " + OpcodeName(in.opcode) + " record at " +
                     At(abs) + " has length " + std::to_string(in.length) +
                     " past the end of the chunk");
    in.content = records + pos + kRecordPrefixSize;
    bool ok = true;
    switch (static_cast<Opcode>(in.opcode)) {
      case Opcode::kSchema:
        ok = ParseSchema(in);
        break;
      case Opcode::kChannel:
        ok = ParseChannel(in);
        break;
      case Opcode::kMessage:
        ok = ParseMessage(in, records_pos);
        break;
      default:
        if (!IsUnknown(in.opcode))
          return Corrupt("Chunk at " + At(r.pos) + ": " + OpcodeName(in.opcode) + " record at " +
                         At(abs) + " is not allowed inside a chunk");
    }
    if (!ok) return false;
    pos += kRecordPrefixSize + in.length;
  }
  // The chunk's time range must be that of its messages.
  if (out_->messages_.size() > first_message) {
    uint64_t lo = UINT64_MAX, hi = 0;
    for (size_t i = first_message; i < out_->messages_.size(); ++i) {
      lo = std::min(lo, out_->messages_[i].log_time_ns);
      hi = std::max(hi, out_->messages_[i].log_time_ns);
    }
    if (lo != start_time || hi != end_time)
      return Corrupt("Chunk at " + At(r.pos) + ": message time range [" +
                     std::to_string(start_time) + ", " + std::to_string(end_time) +
                     "] differs from that of its messages [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  chunks_[r.pos] = kRecordPrefixSize + r.length;
  ++out_->chunk_count_;
  after_chunk_ = true;
  return true;
}

bool ReaderImpl::ParseMessageIndex(const Record& r) {
  if (!after_chunk_)
    return Corrupt("MessageIndex record at " + At(r.pos) + " does not follow a Chunk");
  ByteReader b(r.content, r.length);
  uint16_t channel_id = 0;
  if (!b.U16(&channel_id)) return FieldError(r, "channel_id");
  ByteReader entries(nullptr, 0);
  if (!b.Region(&entries) || entries.remaining() % 16 != 0) return FieldError(r, "records");
  auto it = last_chunk_messages_.find(channel_id);
  const size_t expected = it == last_chunk_messages_.end() ? 0 : it->second.size();
  if (entries.remaining() / 16 != expected || !last_chunk_indexed_.insert(channel_id).second)
    return Corrupt("MessageIndex record at " + At(r.pos) + " for channel " +
                   std::to_string(channel_id) + " lists " +
                   std::to_string(entries.remaining() / 16) + " messages; the chunk before it " +
                   "holds " + std::to_string(expected));
  while (entries.remaining() > 0) {
    uint64_t log_time = 0, offset = 0;
    entries.U64(&log_time);
    entries.U64(&offset);
    auto m = it->second.find(offset);
    if (m == it->second.end() || m->second != log_time)
      return Corrupt("MessageIndex record at " + At(r.pos) + " points to chunk offset " +
                     std::to_string(offset) + " (log time " + std::to_string(log_time) +
                     "), where the chunk has no such message");
  }
  message_indexes_[r.pos] = channel_id;
  return true;
}

bool ReaderImpl::ParseDataEnd(const Record& r) {
  ByteReader b(r.content, r.length);
  uint32_t crc = 0;
  if (!b.U32(&crc)) return FieldError(r, "data_section_crc");
  if (options_.check_crcs && crc != 0) {
    // The reference readers hash every byte from the start of the file (leading magic included)
    // up to the DataEnd record.
    const uint32_t actual = ComputeCrc32(data_, r.pos);
    if (actual != crc)
      return Corrupt("data section CRC mismatch (stored " + std::to_string(crc) + ", computed " +
                     std::to_string(actual) + "): the file is corrupt");
  }
  return true;
}

bool ReaderImpl::ParseStatistics(const Record& r) {
  ByteReader b(r.content, r.length);
  uint64_t message_count = 0, start = 0, end = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  if (!b.U64(&message_count)) return FieldError(r, "message_count");
  if (!b.U16(&schema_count)) return FieldError(r, "schema_count");
  if (!b.U32(&channel_count)) return FieldError(r, "channel_count");
  if (!b.U32(&attachment_count)) return FieldError(r, "attachment_count");
  if (!b.U32(&metadata_count)) return FieldError(r, "metadata_count");
  if (!b.U32(&chunk_count)) return FieldError(r, "chunk_count");
  if (!b.U64(&start)) return FieldError(r, "message_start_time");
  if (!b.U64(&end)) return FieldError(r, "message_end_time");
  ByteReader counts(nullptr, 0);
  if (!b.Region(&counts) || counts.remaining() % 10 != 0)
    return FieldError(r, "channel_message_counts");
  const std::string where = "Statistics record at " + At(r.pos) + ": ";
  if (message_count != out_->messages_.size())
    return Corrupt(where + "says " + std::to_string(message_count) +
                   " messages, the data section holds " + std::to_string(out_->messages_.size()));
  if (chunk_count != out_->chunk_count_)
    return Corrupt(where + "says " + std::to_string(chunk_count) +
                   " chunks, the data section holds " + std::to_string(out_->chunk_count_));
  std::map<uint16_t, uint64_t> actual;
  uint64_t lo = UINT64_MAX, hi = 0;
  for (const auto& m : out_->messages_) {
    ++actual[m.channel_id];
    lo = std::min(lo, m.log_time_ns);
    hi = std::max(hi, m.log_time_ns);
  }
  if (!out_->messages_.empty() && (start != lo || end != hi))
    return Corrupt(where + "time range differs from that of the messages");
  while (counts.remaining() > 0) {
    uint16_t id = 0;
    uint64_t n = 0;
    counts.U16(&id);
    counts.U64(&n);
    const uint64_t have = actual.count(id) ? actual[id] : 0;
    if (n != have)
      return Corrupt(where + "says channel " + std::to_string(id) + " has " + std::to_string(n) +
                     " messages, the data section holds " + std::to_string(have));
  }
  return true;
}

bool ReaderImpl::ParseChunkIndex(const Record& r) {
  ByteReader b(r.content, r.length);
  uint64_t start = 0, end = 0, chunk_offset = 0, chunk_length = 0, index_length = 0;
  if (!b.U64(&start)) return FieldError(r, "message_start_time");
  if (!b.U64(&end)) return FieldError(r, "message_end_time");
  if (!b.U64(&chunk_offset)) return FieldError(r, "chunk_start_offset");
  if (!b.U64(&chunk_length)) return FieldError(r, "chunk_length");
  ByteReader offsets(nullptr, 0);
  if (!b.Region(&offsets) || offsets.remaining() % 10 != 0)
    return FieldError(r, "message_index_offsets");
  if (!b.U64(&index_length)) return FieldError(r, "message_index_length");
  const std::string where = "ChunkIndex record at " + At(r.pos) + ": ";
  auto chunk = chunks_.find(chunk_offset);
  if (chunk == chunks_.end() || chunk->second != chunk_length)
    return Corrupt(where + "points to a chunk at " + At(chunk_offset) + " of length " +
                   std::to_string(chunk_length) + ", which the data section does not hold");
  while (offsets.remaining() > 0) {
    uint16_t id = 0;
    uint64_t off = 0;
    offsets.U16(&id);
    offsets.U64(&off);
    auto mi = message_indexes_.find(off);
    if (mi == message_indexes_.end() || mi->second != id)
      return Corrupt(where + "points to a MessageIndex for channel " + std::to_string(id) + " at " +
                     At(off) + ", which the data section does not hold");
  }
  ++chunk_index_count_;
  return true;
}

bool ReaderImpl::ParseSummaryOffset(const Record& r) {
  ByteReader b(r.content, r.length);
  uint8_t opcode = 0;
  uint64_t start = 0, length = 0;
  if (!b.U8(&opcode)) return FieldError(r, "group_opcode");
  if (!b.U64(&start)) return FieldError(r, "group_start");
  if (!b.U64(&length)) return FieldError(r, "group_length");
  if (summary_start_ == 0 || start < summary_start_ || start > first_summary_offset_ ||
      length > first_summary_offset_ - start)
    return Corrupt("SummaryOffset record at " + At(r.pos) + " points outside the summary section");
  // The group must start on a record of that opcode.
  if (data_[start] != opcode)
    return Corrupt("SummaryOffset record at " + At(r.pos) + " says " + OpcodeName(opcode) +
                   " records start at " + At(start) + ", but a " + OpcodeName(data_[start]) +
                   " record is there");
  return true;
}

bool ReaderImpl::ParseFooter(const Record& r) {
  if (r.length != kFooterContentSize)
    return Corrupt("Footer record at " + At(r.pos) + " has length " + std::to_string(r.length) +
                   ", expected 20");
  ByteReader b(r.content, r.length);
  uint64_t summary_start = 0, summary_offset_start = 0;
  uint32_t crc = 0;
  b.U64(&summary_start);
  b.U64(&summary_offset_start);
  b.U32(&crc);
  const uint64_t expected_offsets = summary_offsets_started_ ? first_summary_offset_ : 0;
  if (summary_start != summary_start_ && !(summary_start_ == 0 && summary_start == r.pos))
    return Corrupt("Footer: summary_start is " + std::to_string(summary_start) +
                   ", but the summary section starts at " + std::to_string(summary_start_));
  if (summary_offset_start != expected_offsets)
    return Corrupt("Footer: summary_offset_start is " + std::to_string(summary_offset_start) +
                   ", but the summary offset section starts at " +
                   std::to_string(expected_offsets));
  if (options_.check_crcs && crc != 0 && summary_start != 0) {
    // Summary CRC: from the summary start through the footer's summary_offset_start field.
    const uint64_t end = r.pos + kRecordPrefixSize + 16;
    const uint32_t actual = ComputeCrc32(data_ + summary_start, end - summary_start);
    if (actual != crc)
      return Corrupt("summary CRC mismatch (stored " + std::to_string(crc) + ", computed " +
                     std::to_string(actual) + "): the file is corrupt");
  }
  return true;
}

bool ReaderImpl::CheckClosingMagic(uint64_t pos) {
  const uint64_t left = size_ - pos;
  if (left < kMagicSize)
    return Fail(Failure::kTruncated,
                "file ends inside the closing magic at " + At(pos) + ": truncated file");
  if (std::memcmp(data_ + pos, kMagic, kMagicSize) != 0)
    return Corrupt("bad closing magic at " + At(pos) + ": corrupt file");
  if (left > kMagicSize)
    return Corrupt(std::to_string(left - kMagicSize) + " stray bytes after the closing magic");
  return true;
}

Status ReaderImpl::Finish() {
  std::stable_sort(
      out_->messages_.begin(), out_->messages_.end(),
      [](const MessageView& a, const MessageView& b) { return a.log_time_ns < b.log_time_ns; });
  return Status::Ok();
}

Status ReaderImpl::Run() {
  if (size_ < kMagicSize)
    return Status::Error(size_ == 0 ? "empty file: not an MCAP file"
                                    : "file is " + std::to_string(size_) +
                                          " bytes, shorter than the MCAP magic: truncated file");
  if (std::memcmp(data_, kMagic, kMagicSize) != 0)
    return Status::Error(
        "bad magic: not an MCAP version 0 file (expected \\x89MCAP0\\r\\n at offset 0)");
  Record r;
  if (!ReadFileRecord(kMagicSize, &r)) return Status::Error(error_);
  if (r.opcode != static_cast<uint8_t>(Opcode::kHeader))
    return Status::Error("expected a Header record at offset 8, found " + OpcodeName(r.opcode) +
                         ": corrupt file");
  if (!ParseHeader(r)) return Status::Error(error_);
  uint64_t pos = kMagicSize + kRecordPrefixSize + r.length;

  // A truncation anywhere after the header is recoverable on request.
  auto fail = [&]() -> Status {
    if (failure_ == Failure::kTruncated && options_.recover_truncated) {
      out_->truncated_ = true;
      out_->truncation_note_ = error_;
      out_->has_summary_ = false;
      return Finish();
    }
    return Status::Error(error_);
  };

  // Data section.
  bool footer_reached = false;
  for (;;) {
    if (pos == size_) {
      Fail(Failure::kTruncated,
           "file ends at " + At(pos) + " without a DataEnd/Footer record: truncated file");
      return fail();
    }
    if (!ReadFileRecord(pos, &r)) return fail();
    const auto op = static_cast<Opcode>(r.opcode);
    bool ok = true;
    const bool was_after_chunk = after_chunk_;
    after_chunk_ = false;
    switch (op) {
      case Opcode::kSchema:
        ok = ParseSchema(r);
        break;
      case Opcode::kChannel:
        ok = ParseChannel(r);
        break;
      case Opcode::kMessage:
        ok = ParseMessage(r, 0);
        break;
      case Opcode::kChunk:
        ok = ParseChunk(r);
        break;
      case Opcode::kMessageIndex:
        after_chunk_ = was_after_chunk;
        ok = ParseMessageIndex(r);
        break;
      case Opcode::kAttachment:
      case Opcode::kMetadata:
        break;  // not used by this project; skipped
      case Opcode::kDataEnd:
        ok = ParseDataEnd(r);
        break;
      case Opcode::kFooter:
        footer_reached = true;
        break;
      default:
        if (!IsUnknown(r.opcode) || IsSummaryOnly(r.opcode))
          ok = Corrupt(OpcodeName(r.opcode) + " record at " + At(r.pos) +
                       " is not allowed in the data section: corrupt file");
    }
    if (!ok) return fail();
    if (footer_reached) break;
    pos += kRecordPrefixSize + r.length;
    if (op == Opcode::kDataEnd) break;
  }

  // Summary and summary offset sections.
  while (!footer_reached) {
    if (pos == size_) {
      Fail(Failure::kTruncated, "file ends at " + At(pos) + " without a Footer: truncated file");
      return fail();
    }
    if (!ReadFileRecord(pos, &r)) return fail();
    const auto op = static_cast<Opcode>(r.opcode);
    if (op == Opcode::kFooter) break;
    if (summary_start_ == 0) summary_start_ = pos;
    bool ok = true;
    if (op == Opcode::kSummaryOffset) {
      if (!summary_offsets_started_) {
        summary_offsets_started_ = true;
        first_summary_offset_ = pos;
      }
      ok = ParseSummaryOffset(r);
    } else if (summary_offsets_started_) {
      ok = Corrupt(OpcodeName(r.opcode) + " record at " + At(r.pos) +
                   " follows the summary offset section: corrupt file");
    } else {
      switch (op) {
        case Opcode::kSchema:
          ok = ParseSchema(r);
          break;
        case Opcode::kChannel:
          ok = ParseChannel(r);
          break;
        case Opcode::kStatistics:
          ok = ParseStatistics(r);
          break;
        case Opcode::kChunkIndex:
          ok = ParseChunkIndex(r);
          break;
        case Opcode::kAttachmentIndex:
        case Opcode::kMetadataIndex:
          break;
        default:
          if (!IsUnknown(r.opcode))
            ok = Corrupt(OpcodeName(r.opcode) + " record at " + At(r.pos) +
                         " is not allowed in the summary section: corrupt file");
      }
    }
    if (!ok) return fail();
    pos += kRecordPrefixSize + r.length;
  }
  if (chunk_index_count_ != 0 && chunk_index_count_ != out_->chunk_count_) {
    Corrupt("the summary indexes " + std::to_string(chunk_index_count_) + " of the " +
            std::to_string(out_->chunk_count_) + " chunks: corrupt file");
    return fail();
  }
  footer_pos_ = pos;
  if (!ParseFooter(r)) return fail();
  if (!CheckClosingMagic(pos + kRecordPrefixSize + r.length)) return fail();
  out_->has_summary_ = summary_start_ != 0;
  return Finish();
}

Result<McapReader> McapReader::FromBytes(std::vector<uint8_t> bytes, const ReaderOptions& options) {
  McapReader reader;
  reader.bytes_ = std::make_shared<const std::vector<uint8_t>>(std::move(bytes));
  ReaderImpl impl(&reader, options);
  if (Status s = impl.Run(); !s) return Result<McapReader>::Error(s.reason);
  return Result<McapReader>::Ok(std::move(reader));
}

Result<McapReader> McapReader::Open(const std::string& path, const ReaderOptions& options) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Result<McapReader>::Error("cannot open '" + path + "': " + std::strerror(errno));
  std::vector<uint8_t> bytes;
  uint8_t buf[1 << 16];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) return Result<McapReader>::Error("read error on '" + path + "'");
  auto r = FromBytes(std::move(bytes), options);
  if (!r) return Result<McapReader>::Error(path + ": " + r.reason);
  return r;
}

std::vector<TopicSummary> McapReader::Topics() const {
  std::map<uint16_t, TopicSummary> by_id;
  for (const auto& [id, c] : channels_) {
    TopicSummary& t = by_id[id];
    t.channel_id = id;
    t.topic = c.topic;
    t.message_encoding = c.message_encoding;
    auto s = schemas_.find(c.schema_id);
    if (s != schemas_.end()) t.schema_name = s->second.name;
  }
  for (const auto& m : messages_) {
    TopicSummary& t = by_id[m.channel_id];
    if (t.message_count == 0) t.first_log_time_ns = m.log_time_ns;
    t.first_log_time_ns = std::min(t.first_log_time_ns, m.log_time_ns);
    t.last_log_time_ns = std::max(t.last_log_time_ns, m.log_time_ns);
    ++t.message_count;
  }
  std::vector<TopicSummary> out;
  for (auto& [id, t] : by_id) out.push_back(std::move(t));
  return out;
}

}  // namespace roamer::mcap
