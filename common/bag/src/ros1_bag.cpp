#include "roamer/bag/ros1_bag.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace roamer::bag {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicSize = 13;
constexpr size_t kBagHeaderRecordSize = 4096;

enum Op : uint8_t { kMsgData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05, kChunkInfo = 0x06, kConnection = 0x07 };

uint32_t Le32(const uint8_t* p) { return p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24; }
uint64_t Le64(const uint8_t* p) { return Le32(p) | static_cast<uint64_t>(Le32(p + 4)) << 32; }
uint64_t RosTimeNs(const std::string& v) {
  const auto* p = reinterpret_cast<const uint8_t*>(v.data());
  return static_cast<uint64_t>(Le32(p)) * 1'000'000'000ULL + Le32(p + 4);
}

struct Record {
  std::map<std::string, std::string> header;
  const uint8_t* data = nullptr;
  uint32_t data_len = 0;
  uint64_t pos = 0;
};

// Parses a header block "<len>name=value..." into fields; false with a reason on damage.
bool ParseHeader(const uint8_t* p, size_t n, std::map<std::string, std::string>* out, std::string* why) {
  size_t i = 0;
  while (i < n) {
    if (n - i < 4) return (*why = "header field length cut off", false);
    const uint32_t len = Le32(p + i);
    i += 4;
    if (len > n - i) return (*why = "header field of " + std::to_string(len) + " bytes runs past the header", false);
    const char* f = reinterpret_cast<const char*>(p + i);
    const void* eq = std::memchr(f, '=', len);
    if (eq == nullptr) return (*why = "header field without '='", false);
    const size_t k = static_cast<const char*>(eq) - f;
    (*out)[std::string(f, k)] = std::string(f + k + 1, len - k - 1);
    i += len;
  }
  return true;
}

// Reads the record at `pos` of a buffer of `size` bytes; `base` is the file offset of buffer[0]
// (for messages), `where` names the buffer in errors.
bool ReadRecord(const uint8_t* buf, size_t size, size_t pos, Record* r, std::string* why, const std::string& where) {
  r->pos = pos;
  if (size - pos < 4) return (*why = where + ": record at " + std::to_string(pos) + " cut off (truncated)", false);
  const uint32_t hlen = Le32(buf + pos);
  if (hlen > size - pos - 4)
    return (*why = where + ": record header at " + std::to_string(pos) + " (" + std::to_string(hlen) +
                   " bytes) runs past the end (truncated)", false);
  r->header.clear();
  std::string hwhy;
  if (!ParseHeader(buf + pos + 4, hlen, &r->header, &hwhy))
    return (*why = where + ": record at " + std::to_string(pos) + ": " + hwhy, false);
  const size_t dpos = pos + 4 + hlen;
  if (size - dpos < 4) return (*why = where + ": record at " + std::to_string(pos) + ": data length cut off (truncated)", false);
  r->data_len = Le32(buf + dpos);
  if (r->data_len > size - dpos - 4)
    return (*why = where + ": record at " + std::to_string(pos) + ": data of " + std::to_string(r->data_len) +
                   " bytes runs past the end (truncated)", false);
  r->data = buf + dpos + 4;
  return true;
}

bool Field(const Record& r, const char* name, size_t size, std::string* v) {
  auto it = r.header.find(name);
  if (it == r.header.end() || (size != 0 && it->second.size() != size)) return false;
  *v = it->second;
  return true;
}

void PutField(std::vector<uint8_t>* b, const std::string& name, const std::string& value) {
  const uint32_t len = static_cast<uint32_t>(name.size() + 1 + value.size());
  for (int i = 0; i < 4; ++i) b->push_back(static_cast<uint8_t>(len >> (8 * i)));
  b->insert(b->end(), name.begin(), name.end());
  b->push_back('=');
  b->insert(b->end(), value.begin(), value.end());
}
std::string U32Bytes(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string U64Bytes(uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), 8); }
std::string TimeBytes(uint64_t ns) {
  return U32Bytes(static_cast<uint32_t>(ns / 1'000'000'000ULL)) + U32Bytes(static_cast<uint32_t>(ns % 1'000'000'000ULL));
}
void PutRecord(std::vector<uint8_t>* out, const std::vector<std::pair<std::string, std::string>>& fields,
               const uint8_t* data, size_t n) {
  std::vector<uint8_t> h;
  for (const auto& [k, v] : fields) PutField(&h, k, v);
  const uint32_t hl = static_cast<uint32_t>(h.size()), dl = static_cast<uint32_t>(n);
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(hl >> (8 * i)));
  out->insert(out->end(), h.begin(), h.end());
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(dl >> (8 * i)));
  if (n) out->insert(out->end(), data, data + n);
}

}  // namespace

class Ros1Parser {
 public:
  explicit Ros1Parser(Ros1BagReader* r) : r_(r), buf_(r->bytes_->data()), size_(r->bytes_->size()) {}

  Status Run() {
    if (size_ < kMagicSize || std::memcmp(buf_, kMagic, kMagicSize) != 0)
      return Status::Error("not a ROS 1 bag v2.0 (no '#ROSBAG V2.0' line)");
    Record rec;
    std::string why;
    size_t pos = kMagicSize;
    if (!ReadRecord(buf_, size_, pos, &rec, &why, "bag")) return Status::Error(why);
    std::string op, v;
    if (!Field(rec, "op", 1, &op) || static_cast<uint8_t>(op[0]) != kBagHeader)
      return Status::Error("bag: first record is not the bag header");
    if (!Field(rec, "index_pos", 8, &v)) return Status::Error("bag header: no index_pos");
    const uint64_t index_pos = Le64(reinterpret_cast<const uint8_t*>(v.data()));
    if (!Field(rec, "chunk_count", 4, &v)) return Status::Error("bag header: no chunk_count");
    const uint32_t chunk_count = Le32(reinterpret_cast<const uint8_t*>(v.data()));
    if (index_pos == 0)
      return Status::Error("bag: index_pos is 0 — the recording was not closed (run `rosbag reindex` first)");
    if (index_pos > size_)
      return Status::Error("bag: index_pos " + std::to_string(index_pos) + " beyond the file size " +
                           std::to_string(size_) + " (truncated file)");
    pos = rec.data - buf_ + rec.data_len;
    while (pos < size_) {
      if (!ReadRecord(buf_, size_, pos, &rec, &why, "bag")) return Status::Error(why);
      if (!Field(rec, "op", 1, &op)) return Status::Error("bag: record at " + std::to_string(pos) + " without op");
      const uint8_t o = static_cast<uint8_t>(op[0]);
      if (o == kChunk) {
        if (Status s = Chunk(rec); !s) return s;
      } else if (o == kConnection) {
        if (Status s = Connection(rec, "bag"); !s) return s;
      } else if (o != kIndexData && o != kChunkInfo) {
        return Status::Error("bag: record at " + std::to_string(pos) + " has op " + std::to_string(o) +
                             ", not allowed outside a chunk");
      }
      pos = rec.data - buf_ + rec.data_len;
    }
    if (r_->chunk_count_ != chunk_count)
      return Status::Error("bag: header says " + std::to_string(chunk_count) + " chunks, the file holds " +
                           std::to_string(r_->chunk_count_));
    for (const Ros1Message& m : r_->messages_)
      if (!r_->connections_.count(m.conn))
        return Status::Error("bag: message in chunk at " + std::to_string(m.chunk_pos) + " names unknown connection " +
                             std::to_string(m.conn));
    return Status::Ok();
  }

 private:
  Status Connection(const Record& rec, const std::string& where) {
    std::string v, topic;
    if (!Field(rec, "conn", 4, &v) || !Field(rec, "topic", 0, &topic))
      return Status::Error(where + ": connection record at " + std::to_string(rec.pos) + " lacks conn/topic");
    Ros1Connection c;
    c.id = Le32(reinterpret_cast<const uint8_t*>(v.data()));
    c.topic = topic;
    std::map<std::string, std::string> h;
    std::string why;
    if (!ParseHeader(rec.data, rec.data_len, &h, &why))
      return Status::Error(where + ": connection " + std::to_string(c.id) + " (" + topic + "): " + why);
    c.type = h["type"];
    c.md5sum = h["md5sum"];
    c.message_definition = h["message_definition"];
    c.callerid = h["callerid"];
    if (c.type.empty()) return Status::Error(where + ": connection " + std::to_string(c.id) + " (" + topic + ") has no type");
    auto [it, fresh] = r_->connections_.emplace(c.id, c);
    if (!fresh && (it->second.topic != c.topic || it->second.type != c.type))
      return Status::Error(where + ": connection " + std::to_string(c.id) + " redefined with another topic/type");
    return Status::Ok();
  }

  Status Chunk(const Record& rec) {
    const std::string where = "chunk at " + std::to_string(rec.pos);
    std::string comp, v;
    if (!Field(rec, "compression", 0, &comp) || !Field(rec, "size", 4, &v))
      return Status::Error(where + ": no compression/size field");
    const uint32_t size = Le32(reinterpret_cast<const uint8_t*>(v.data()));
    compression::Codec codec;
    if (comp == "none") codec = compression::Codec::kNone;
    else if (comp == "bz2") codec = compression::Codec::kBz2;
    else if (comp == "lz4") codec = compression::Codec::kLz4;
    else return Status::Error(where + ": unknown compression '" + comp + "' (ROS 1 bags use none, bz2, lz4)");
    auto out = std::make_shared<std::vector<uint8_t>>();
    if (Status s = compression::Decompress(codec, rec.data, rec.data_len, size, out.get()); !s)
      return Status::Error(where + " (" + comp + "): " + s.reason);
    ++r_->compressions_[comp];
    ++r_->chunk_count_;
    r_->chunks_.push_back(out);
    const uint8_t* b = out->data();
    size_t pos = 0;
    Record in;
    std::string why, op;
    while (pos < out->size()) {
      if (!ReadRecord(b, out->size(), pos, &in, &why, where)) return Status::Error(why);
      if (!Field(in, "op", 1, &op)) return Status::Error(where + ": record at " + std::to_string(pos) + " without op");
      const uint8_t o = static_cast<uint8_t>(op[0]);
      if (o == kConnection) {
        if (Status s = Connection(in, where); !s) return s;
      } else if (o == kMsgData) {
        if (!Field(in, "conn", 4, &v))
          return Status::Error(where + ": message record at " + std::to_string(pos) + " without conn");
        Ros1Message m;
        m.conn = Le32(reinterpret_cast<const uint8_t*>(v.data()));
        if (!Field(in, "time", 8, &v))
          return Status::Error(where + ": message record at " + std::to_string(pos) + " without time");
        m.time_ns = RosTimeNs(v);
        m.data = in.data;
        m.size = in.data_len;
        m.chunk_pos = rec.pos;
        r_->messages_.push_back(m);
      } else {
        return Status::Error(where + ": record at " + std::to_string(pos) + " has op " + std::to_string(o) +
                             ", not allowed inside a chunk");
      }
      pos = in.data - b + in.data_len;
    }
    return Status::Ok();
  }

  Ros1BagReader* r_;
  const uint8_t* buf_;
  size_t size_;
};

Result<Ros1BagReader> Ros1BagReader::FromBytes(std::vector<uint8_t> bytes) {
  Ros1BagReader r;
  r.bytes_ = std::make_shared<const std::vector<uint8_t>>(std::move(bytes));
  Ros1Parser p(&r);
  if (Status s = p.Run(); !s) return Result<Ros1BagReader>::Error(s.reason);
  return Result<Ros1BagReader>::Ok(std::move(r));
}

Result<Ros1BagReader> Ros1BagReader::Open(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<Ros1BagReader>::Error(path + ": cannot open");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto r = FromBytes(std::move(bytes));
  if (!r) return Result<Ros1BagReader>::Error(path + ": " + r.reason);
  return r;
}

// ------------------------------------------------------------------------------------ writer

Result<std::unique_ptr<Ros1BagWriter>> Ros1BagWriter::Open(const std::string& path, const Ros1WriterOptions& o) {
  using R = Result<std::unique_ptr<Ros1BagWriter>>;
  if (o.compression == compression::Codec::kZstd) return R::Error("ROS 1 bags have no zstd chunks (none, bz2, lz4)");
  std::unique_ptr<Ros1BagWriter> w(new Ros1BagWriter());
  w->file_ = std::fopen(path.c_str(), "wb");
  if (w->file_ == nullptr) return R::Error(path + ": cannot create (" + std::strerror(errno) + ")");
  w->path_ = path;
  w->options_ = o;
  std::vector<uint8_t> b(kMagic, kMagic + kMagicSize);
  b.resize(kMagicSize + kBagHeaderRecordSize, ' ');  // placeholder, rewritten by Close()
  if (Status s = w->Emit(b); !s) return R::Error(s.reason);
  return R::Ok(std::move(w));
}

Ros1BagWriter::~Ros1BagWriter() {
  if (!closed_) (void)Close();
}

Status Ros1BagWriter::Emit(const std::vector<uint8_t>& b) {
  if (!b.empty() && std::fwrite(b.data(), 1, b.size(), file_) != b.size())
    return Status::Error(path_ + ": write failed (" + std::strerror(errno) + ")");
  offset_ += b.size();
  return Status::Ok();
}

Result<uint32_t> Ros1BagWriter::AddConnection(const std::string& topic, const std::string& type,
                                              const std::string& md5sum, const std::string& definition) {
  Ros1Connection c;
  c.id = static_cast<uint32_t>(conns_.size());
  c.topic = topic;
  c.type = type;
  c.md5sum = md5sum;
  c.message_definition = definition;
  c.callerid = "/roamer_bag_export";
  conns_.push_back(c);
  conn_in_chunk_.push_back(false);
  return Result<uint32_t>::Ok(c.id);
}

namespace {
std::vector<uint8_t> ConnectionRecord(const Ros1Connection& c) {
  std::vector<uint8_t> data;
  PutField(&data, "topic", c.topic);
  PutField(&data, "type", c.type);
  PutField(&data, "md5sum", c.md5sum);
  PutField(&data, "message_definition", c.message_definition);
  PutField(&data, "callerid", c.callerid);
  PutField(&data, "latching", "0");
  std::vector<uint8_t> out;
  PutRecord(&out, {{"op", std::string(1, static_cast<char>(kConnection))}, {"conn", U32Bytes(c.id)}, {"topic", c.topic}},
            data.data(), data.size());
  return out;
}
}  // namespace

Status Ros1BagWriter::Write(uint32_t conn, uint64_t time_ns, const uint8_t* data, size_t size) {
  if (closed_) return Status::Error("bag writer closed");
  if (conn >= conns_.size()) return Status::Error("unknown connection " + std::to_string(conn));
  if (!conn_in_chunk_[conn]) {
    const std::vector<uint8_t> c = ConnectionRecord(conns_[conn]);
    chunk_.insert(chunk_.end(), c.begin(), c.end());
    conn_in_chunk_[conn] = true;
  }
  if (chunk_index_.empty()) chunk_start_ns_ = chunk_end_ns_ = time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, time_ns);
  chunk_index_[conn].emplace_back(time_ns, static_cast<uint32_t>(chunk_.size()));
  PutRecord(&chunk_, {{"op", std::string(1, static_cast<char>(kMsgData))}, {"conn", U32Bytes(conn)}, {"time", TimeBytes(time_ns)}},
            data, size);
  if (chunk_.size() >= options_.chunk_size_bytes) return FlushChunk();
  return Status::Ok();
}

Status Ros1BagWriter::FlushChunk() {
  if (chunk_.empty()) return Status::Ok();
  std::vector<uint8_t> packed;
  if (Status s = compression::Compress(options_.compression, chunk_.data(), chunk_.size(), &packed); !s) return s;
  ChunkInfo info{offset_, chunk_start_ns_, chunk_end_ns_, {}};
  std::vector<uint8_t> out;
  PutRecord(&out, {{"op", std::string(1, static_cast<char>(kChunk))}, {"compression", compression::ToString(options_.compression)},
                   {"size", U32Bytes(static_cast<uint32_t>(chunk_.size()))}},
            packed.data(), packed.size());
  for (const auto& [conn, entries] : chunk_index_) {
    std::vector<uint8_t> data;
    for (const auto& [t, off] : entries) {
      const std::string tb = TimeBytes(t) + U32Bytes(off);
      data.insert(data.end(), tb.begin(), tb.end());
    }
    PutRecord(&out, {{"op", std::string(1, static_cast<char>(kIndexData))}, {"ver", U32Bytes(1)}, {"conn", U32Bytes(conn)},
                     {"count", U32Bytes(static_cast<uint32_t>(entries.size()))}},
              data.data(), data.size());
    info.counts[conn] = static_cast<uint32_t>(entries.size());
  }
  if (Status s = Emit(out); !s) return s;
  chunk_infos_.push_back(std::move(info));
  chunk_.clear();
  chunk_index_.clear();
  std::fill(conn_in_chunk_.begin(), conn_in_chunk_.end(), false);
  return Status::Ok();
}

Status Ros1BagWriter::Close() {
  if (closed_) return Status::Ok();
  closed_ = true;
  Status st = FlushChunk();
  const uint64_t index_pos = offset_;
  std::vector<uint8_t> out;
  for (const Ros1Connection& c : conns_) {
    const std::vector<uint8_t> r = ConnectionRecord(c);
    out.insert(out.end(), r.begin(), r.end());
  }
  for (const ChunkInfo& ci : chunk_infos_) {
    std::vector<uint8_t> data;
    for (const auto& [conn, n] : ci.counts) {
      const std::string b = U32Bytes(conn) + U32Bytes(n);
      data.insert(data.end(), b.begin(), b.end());
    }
    PutRecord(&out, {{"op", std::string(1, static_cast<char>(kChunkInfo))}, {"ver", U32Bytes(1)}, {"chunk_pos", U64Bytes(ci.pos)},
                     {"start_time", TimeBytes(ci.start_ns)}, {"end_time", TimeBytes(ci.end_ns)},
                     {"count", U32Bytes(static_cast<uint32_t>(ci.counts.size()))}},
              data.data(), data.size());
  }
  if (st) st = Emit(out);
  // The bag header record, padded with spaces in its data to 4096 bytes in total.
  std::vector<uint8_t> h;
  std::vector<uint8_t> fields;
  PutField(&fields, "op", std::string(1, static_cast<char>(kBagHeader)));
  PutField(&fields, "index_pos", U64Bytes(index_pos));
  PutField(&fields, "conn_count", U32Bytes(static_cast<uint32_t>(conns_.size())));
  PutField(&fields, "chunk_count", U32Bytes(static_cast<uint32_t>(chunk_infos_.size())));
  const std::vector<uint8_t> pad(kBagHeaderRecordSize - 8 - fields.size(), ' ');
  PutRecord(&h, {{"op", std::string(1, static_cast<char>(kBagHeader))}, {"index_pos", U64Bytes(index_pos)},
                 {"conn_count", U32Bytes(static_cast<uint32_t>(conns_.size()))},
                 {"chunk_count", U32Bytes(static_cast<uint32_t>(chunk_infos_.size()))}},
            pad.data(), pad.size());
  if (st && (std::fseek(file_, static_cast<long>(kMagicSize), SEEK_SET) != 0 || std::fwrite(h.data(), 1, h.size(), file_) != h.size()))
    st = Status::Error(path_ + ": cannot rewrite the bag header");
  if (std::fclose(file_) != 0 && st) st = Status::Error(path_ + ": close failed");
  file_ = nullptr;
  return st;
}

}  // namespace roamer::bag
