#include "roamer/bag/bag_file.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <numeric>

#include "roamer/bag/ros1_bag.h"
#include "roamer/bag/ros_types.h"
#include "roamer/mcap/reader.h"
#include "roamer/mcap/writer.h"

namespace roamer::bag {

const char* ToString(BagFormat f) { return f == BagFormat::kRos1Bag ? "ros1-bag" : "mcap-ros2"; }

int BagFile::FindTopic(const std::string& name) const {
  for (size_t i = 0; i < topics_.size(); ++i)
    if (topics_[i].name == name) return static_cast<int>(i);
  return -1;
}

Result<Value> BagFile::Decode(const BagMessage& m) const {
  const BagTopic& t = topics_.at(m.topic);
  const std::string where = "topic " + t.name + " message " + std::to_string(m.index) + ": ";
  if (!t.schema) return Result<Value>::Error(where + t.schema_error);
  auto v = DecodeMessage(*t.schema, format_ == BagFormat::kRos1Bag ? WireFormat::kRos1 : WireFormat::kCdr, m.data, m.size);
  if (!v) return Result<Value>::Error(where + v.reason);
  return v;
}

namespace {

void SortByTime(std::vector<BagMessage>* msgs) {
  std::stable_sort(msgs->begin(), msgs->end(),
                   [](const BagMessage& a, const BagMessage& b) { return a.log_time_ns < b.log_time_ns; });
}

}  // namespace

Result<BagFile> BagFile::Open(const std::string& path) {
  using R = Result<BagFile>;
  char head[13] = {};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return R::Error(path + ": cannot open");
    in.read(head, sizeof head);
  }
  BagFile f;
  if (std::memcmp(head, "#ROSBAG V2.0\n", 13) == 0) {
    f.format_ = BagFormat::kRos1Bag;
    auto r = Ros1BagReader::Open(path);
    if (!r) return R::Error(r.reason);
    auto reader = std::make_shared<Ros1BagReader>(std::move(*r));
    // One topic per (topic name); several connections may publish it (same type required).
    std::map<uint32_t, size_t> conn_topic;
    for (const auto& [id, c] : reader->connections()) {
      int t = f.FindTopic(c.topic);
      const std::string type = NormalizeTypeName(c.type);
      if (t < 0) {
        BagTopic bt;
        bt.name = c.topic;
        bt.type = type;
        auto s = MessageSchema::Parse(type, c.message_definition, Dialect::kRos1);
        if (s) bt.schema = std::make_shared<const MessageSchema>(std::move(*s));
        else bt.schema_error = "message definition: " + s.reason;
        f.topics_.push_back(std::move(bt));
        t = static_cast<int>(f.topics_.size() - 1);
      } else if (f.topics_[t].type != type) {
        return R::Error(path + ": topic " + c.topic + " recorded with two types (" + f.topics_[t].type + ", " + type + ")");
      }
      conn_topic[id] = static_cast<size_t>(t);
    }
    for (const Ros1Message& m : reader->messages()) {
      BagMessage bm;
      bm.topic = conn_topic.at(m.conn);
      bm.log_time_ns = m.time_ns;
      bm.data = m.data;
      bm.size = m.size;
      f.messages_.push_back(bm);
    }
    for (const auto& [name, n] : reader->compressions()) f.compressions_[name] = n;
    f.keep_ = reader;
  } else if (static_cast<uint8_t>(head[0]) == 0x89 && std::memcmp(head + 1, "MCAP", 4) == 0) {
    f.format_ = BagFormat::kMcapRos2;
    auto r = mcap::McapReader::Open(path);
    if (!r) return R::Error(r.reason);
    auto reader = std::make_shared<mcap::McapReader>(std::move(*r));
    std::map<uint16_t, size_t> chan_topic;
    for (const auto& [id, c] : reader->channels()) {
      BagTopic bt;
      bt.name = c.topic;
      if (c.message_encoding != "cdr") {
        bt.schema_error = "message encoding '" + c.message_encoding + "' is not cdr (not a ROS 2 channel)";
      } else if (c.schema_id == 0 || !reader->schemas().count(c.schema_id)) {
        bt.schema_error = "channel has no schema";
      } else {
        const mcap::SchemaInfo& s = reader->schemas().at(c.schema_id);
        bt.type = NormalizeTypeName(s.name);
        if (s.encoding != "ros2msg") {
          bt.schema_error = "schema encoding '" + s.encoding + "' is not ros2msg";
        } else {
          auto ms = MessageSchema::Parse(s.name, s.data, Dialect::kRos2);
          if (ms) bt.schema = std::make_shared<const MessageSchema>(std::move(*ms));
          else bt.schema_error = "schema: " + ms.reason;
        }
      }
      int t = f.FindTopic(c.topic);
      if (t < 0) {
        f.topics_.push_back(std::move(bt));
        t = static_cast<int>(f.topics_.size() - 1);
      }
      chan_topic[id] = static_cast<size_t>(t);
    }
    for (const mcap::MessageView& m : reader->messages()) {
      BagMessage bm;
      bm.topic = chan_topic.at(m.channel_id);
      bm.log_time_ns = m.log_time_ns;
      bm.data = m.data;
      bm.size = m.size;
      f.messages_.push_back(bm);
    }
    f.compressions_["mcap chunks"] = reader->chunk_count();
    f.keep_ = reader;
  } else {
    return R::Error(path + ": neither a ROS 1 bag (#ROSBAG V2.0) nor an MCAP file (magic 0x89 MCAP)");
  }
  SortByTime(&f.messages_);
  std::vector<uint64_t> counts(f.topics_.size(), 0);
  for (BagMessage& m : f.messages_) m.index = counts[m.topic]++;
  for (size_t i = 0; i < f.topics_.size(); ++i) f.topics_[i].message_count = counts[i];
  return R::Ok(std::move(f));
}

namespace {

class Ros1Writer : public BagWriter {
 public:
  std::unique_ptr<Ros1BagWriter> w;
  std::vector<std::shared_ptr<MessageSchema>> schemas;
  std::vector<uint32_t> conns;
  std::vector<uint8_t> buf;
  Result<int> AddTopic(const std::string& topic, const std::string& type) override {
    auto def = StandardDefinition(type, Dialect::kRos1);
    if (!def) return Result<int>::Error(def.reason);
    auto s = MessageSchema::Parse(type, *def, Dialect::kRos1);
    if (!s) return Result<int>::Error(s.reason);
    auto c = w->AddConnection(topic, type, StandardMd5(type), *def);
    if (!c) return Result<int>::Error(c.reason);
    schemas.push_back(std::make_shared<MessageSchema>(std::move(*s)));
    conns.push_back(*c);
    return Result<int>::Ok(static_cast<int>(conns.size() - 1));
  }
  Status Write(int topic, uint64_t t, const Value& msg) override {
    if (topic < 0 || static_cast<size_t>(topic) >= conns.size()) return Status::Error("unknown topic id");
    if (Status s = EncodeMessage(*schemas[topic], WireFormat::kRos1, msg, &buf); !s) return s;
    return w->Write(conns[topic], t, buf.data(), buf.size());
  }
  Status Close() override { return w->Close(); }
};

class McapRos2Writer : public BagWriter {
 public:
  std::unique_ptr<mcap::McapWriter> w;
  std::vector<std::shared_ptr<MessageSchema>> schemas;
  std::vector<uint16_t> channels;
  std::vector<uint32_t> seqs;
  std::vector<uint8_t> buf;
  Result<int> AddTopic(const std::string& topic, const std::string& type) override {
    auto def = StandardDefinition(type, Dialect::kRos2);
    if (!def) return Result<int>::Error(def.reason);
    auto s = MessageSchema::Parse(type, *def, Dialect::kRos2);
    if (!s) return Result<int>::Error(s.reason);
    // rosbag2 names schemas "pkg/msg/Type".
    const size_t slash = type.find('/');
    auto sid = w->AddSchema(type.substr(0, slash) + "/msg" + type.substr(slash), "ros2msg", *def);
    if (!sid) return Result<int>::Error(sid.reason);
    auto cid = w->AddChannel(*sid, topic, "cdr");
    if (!cid) return Result<int>::Error(cid.reason);
    schemas.push_back(std::make_shared<MessageSchema>(std::move(*s)));
    channels.push_back(*cid);
    seqs.push_back(0);
    return Result<int>::Ok(static_cast<int>(channels.size() - 1));
  }
  Status Write(int topic, uint64_t t, const Value& msg) override {
    if (topic < 0 || static_cast<size_t>(topic) >= channels.size()) return Status::Error("unknown topic id");
    if (Status s = EncodeMessage(*schemas[topic], WireFormat::kCdr, msg, &buf); !s) return s;
    mcap::OutgoingMessage m;
    m.channel_id = channels[topic];
    m.sequence = seqs[topic]++;
    m.log_time_ns = t;
    m.publish_time_ns = t;
    m.data = buf.data();
    m.size = buf.size();
    return w->WriteMessage(m);
  }
  Status Close() override { return w->Close(); }
};

}  // namespace

Result<std::unique_ptr<BagWriter>> BagWriter::Open(const std::string& path, const Options& o) {
  using R = Result<std::unique_ptr<BagWriter>>;
  if (o.format == BagFormat::kRos1Bag) {
    Ros1WriterOptions ro;
    if (o.compression == "none") ro.compression = compression::Codec::kNone;
    else if (o.compression == "bz2") ro.compression = compression::Codec::kBz2;
    else if (o.compression == "lz4") ro.compression = compression::Codec::kLz4;
    else return R::Error("ROS 1 bag compression '" + o.compression + "': none, bz2 or lz4");
    auto w = Ros1BagWriter::Open(path, ro);
    if (!w) return R::Error(w.reason);
    auto out = std::make_unique<Ros1Writer>();
    out->w = std::move(*w);
    out->dialect_ = Dialect::kRos1;
    return R::Ok(std::move(out));
  }
  mcap::WriterOptions mo;
  mo.profile = "ros2";
  mo.library = "roamer_bag_export";
  if (o.compression == "none") mo.compression = "";
  else if (o.compression == "zstd" || o.compression == "lz4") mo.compression = o.compression;
  else return R::Error("MCAP compression '" + o.compression + "': none, zstd or lz4");
  auto w = mcap::McapWriter::OpenFile(path, mo);
  if (!w) return R::Error(w.reason);
  auto out = std::make_unique<McapRos2Writer>();
  out->w = std::move(*w);
  out->dialect_ = Dialect::kRos2;
  return R::Ok(std::move(out));
}

}  // namespace roamer::bag
