// roamer_record: subscribes to ROAMER topics and writes them to an MCAP file.
//   roamer_record --out FILE.mcap [--domain N] [--topics a,b,c] [--duration S] [--profiles XML]
// Each topic becomes one MCAP channel (message encoding "cdr") with its type's IDL as an "omgidl"
// schema; each sample is stored as the CDR bytes Fast DDS puts on the wire. log_time is the
// receive time on the host clock, publish_time the sample's MessageHeader.stamp_ns. SIGINT or
// SIGTERM (or the end of --duration) closes the file properly; chunks are flushed every second so
// a crash loses at most about one second (`roamer_mcap info --recover` reads such a file).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "roamer/cli/cli.h"
#include "roamer/mcap/writer.h"
#include "topic_registry.h"

using namespace roamer;

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    const std::string item =
        s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Per-topic counters, printed at the end.
struct TopicStats {
  uint64_t written = 0;
  uint64_t write_errors = 0;
  uint64_t negative_stamps = 0;
};

struct Options {
  std::string out, topics = "all", profiles;
  int domain = -1;          ///< -1: ROAMER_DOMAIN_ID or 0
  double duration_s = -1.0; ///< -1: until SIGINT/SIGTERM
};

void AddOptions(CLI::App& app, Options* o) {
  std::string known;
  for (const auto& t : record::KnownTopics()) known += (known.empty() ? "" : ", ") + t.topic;
  app.add_option("--out", o->out, "MCAP file to write")->required();
  app.add_option("--domain", o->domain, "DDS domain (wins over ROAMER_DOMAIN_ID)")->check(cli::kDomainId);
  app.add_option("--topics", o->topics, "comma-separated topics, or all (" + known + ")")->capture_default_str();
  app.add_option("--duration", o->duration_s, "stop after S seconds")->check(cli::kPositive);
  app.add_option("--profiles", o->profiles, "Fast DDS XML profiles file");
}

// One recording: Select() the topics, Open() the file with a schema and channel per topic,
// Subscribe(), Record() until the signal or the duration, then Close() and Report().
class Recorder {
 public:
  explicit Recorder(Options o) : o_(std::move(o)) {}

  int Run() {
    if (int rc = Select(); rc) return rc;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    if (int rc = Open(); rc) return rc;
    if (int rc = Subscribe(); rc) return rc;
    std::fprintf(stderr, "roamer_record: recording %zu topic(s) on domain %d to %s\n", topics_.size(),
                 participant_->domain_id(), o_.out.c_str());
    int rc = Record();
    subs_.clear();  // no callback runs after this
    participant_.reset();
    if (int close_rc = Close(); close_rc) return close_rc;
    return Report() ? 1 : rc;
  }

 private:
  static int Fail(const std::string& why, int rc = 1) {
    std::fprintf(stderr, "roamer_record: %s\n", why.c_str());
    return rc;
  }

  int Select() {
    if (o_.topics == "all") {
      for (const auto& t : record::KnownTopics()) topics_.push_back(&t);
    } else {
      for (const auto& name : Split(o_.topics)) {
        const record::TopicInfo* t = record::FindTopic(name);
        if (!t) return Fail("unknown topic '" + name + "' (see --help)", 2);
        if (std::find(topics_.begin(), topics_.end(), t) == topics_.end()) topics_.push_back(t);
      }
    }
    if (topics_.empty()) return Fail("no topics", 2);
    stats_.resize(topics_.size());
    return 0;
  }

  int Open() {
    auto writer = mcap::McapWriter::OpenFile(o_.out);
    if (!writer) return Fail(writer.reason);
    writer_ = std::move(*writer);
    std::map<std::string, uint16_t> schema_ids;
    for (const auto* t : topics_) {
      if (!schema_ids.count(t->type_name)) {
        auto text = record::SchemaText(*t);
        if (!text) return Fail("schema of " + t->type_name + ": " + text.reason);
        auto id = writer_->AddSchema(t->type_name, "omgidl", *text);
        if (!id) return Fail(id.reason);
        schema_ids[t->type_name] = *id;
      }
      auto ch = writer_->AddChannel(schema_ids[t->type_name], t->topic, "cdr");
      if (!ch) return Fail(ch.reason);
      channel_ids_.push_back(*ch);
    }
    return 0;
  }

  int Subscribe() {
    try {
      transport::ParticipantOptions po;
      po.name = "roamer_record";
      po.profiles_file = o_.profiles;
      if (o_.domain >= 0) {
        // An explicit --domain wins over ROAMER_DOMAIN_ID (which the transport otherwise prefers).
        setenv("ROAMER_DOMAIN_ID", std::to_string(o_.domain).c_str(), 1);
        po.domain_id = o_.domain;
      }
      participant_ = transport::Participant::Create(po);
      for (size_t k = 0; k < topics_.size(); ++k) {
        const uint16_t channel = channel_ids_[k];
        TopicStats* st = &stats_[k];
        subs_.push_back(topics_[k]->subscribe(*participant_, [this, channel, st](const record::RawSample& s) {
          mcap::OutgoingMessage m;
          m.channel_id = channel;
          m.sequence = s.seq;
          m.log_time_ns = static_cast<uint64_t>(std::max<int64_t>(0, s.reception_ns));
          m.publish_time_ns = static_cast<uint64_t>(std::max<int64_t>(0, s.stamp_ns));
          m.data = s.cdr;
          m.size = s.size;
          std::lock_guard<std::mutex> lock(mu_);
          if (s.stamp_ns < 0) ++st->negative_stamps;
          if (writer_->WriteMessage(m)) {
            ++st->written;
          } else {
            ++st->write_errors;
          }
        }));
      }
    } catch (const std::exception& e) {
      return Fail(e.what());
    }
    return 0;
  }

  // Until the signal or the duration; a chunk is flushed every second (a crash loses ~1 s).
  int Record() {
    const auto start = std::chrono::steady_clock::now();
    auto last_flush = start;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      if (o_.duration_s > 0 && std::chrono::duration<double>(now - start).count() >= o_.duration_s) break;
      if (now - last_flush >= std::chrono::seconds(1)) {
        last_flush = now;
        std::lock_guard<std::mutex> lock(mu_);
        if (Status s = writer_->FlushChunk(); !s) return Fail(s.reason);
      }
    }
    return 0;
  }

  int Close() {
    Status closed;
    {
      std::lock_guard<std::mutex> lock(mu_);
      closed = writer_->Close();
    }
    return closed ? 0 : Fail("closing " + o_.out + ": " + closed.reason);
  }

  /// Prints the per-topic counts; true if any write failed.
  bool Report() const {
    uint64_t total = 0;
    bool write_errors = false;
    for (size_t k = 0; k < topics_.size(); ++k) {
      const TopicStats& st = stats_[k];
      std::fprintf(stderr, "  %-24s %8llu messages", topics_[k]->topic.c_str(),
                   static_cast<unsigned long long>(st.written));
      if (st.write_errors)
        std::fprintf(stderr, "  (%llu write errors)", static_cast<unsigned long long>(st.write_errors));
      if (st.negative_stamps)
        std::fprintf(stderr, "  (%llu negative stamps stored as 0)",
                     static_cast<unsigned long long>(st.negative_stamps));
      std::fprintf(stderr, "\n");
      total += st.written;
      write_errors |= st.write_errors > 0;
    }
    std::fprintf(stderr, "roamer_record: wrote %llu messages to %s\n", static_cast<unsigned long long>(total),
                 o_.out.c_str());
    return write_errors;
  }

  const Options o_;
  std::vector<const record::TopicInfo*> topics_;
  std::vector<uint16_t> channel_ids_;
  std::vector<TopicStats> stats_;
  std::mutex mu_;  // guards the writer and the stats: every reader has its own listener thread
  std::unique_ptr<mcap::McapWriter> writer_;
  std::unique_ptr<transport::Participant> participant_;
  std::vector<std::unique_ptr<record::RawSubscription>> subs_;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Subscribes to ROAMER topics and writes them to an MCAP file.", "roamer_record"};
  AddOptions(app, &o);
  if (auto code = cli::Parse(app, argc, argv, 2)) return *code;
  return Recorder(std::move(o)).Run();
}
