// roamer_record: subscribes to ROAMER topics and writes them to an MCAP file.
//   roamer_record --out FILE.mcap [--domain N] [--topics a,b,c] [--duration S] [--profiles XML]
// Each topic becomes one MCAP channel (message encoding "cdr") with its type's IDL as an "omgidl"
// schema; each sample is stored as the CDR bytes Fast DDS puts on the wire. log_time is the
// receive time on the host clock, publish_time the sample's MessageHeader.stamp_ns. SIGINT or
// SIGTERM (or the end of --duration) closes the file properly; chunks are flushed every second so
// a crash loses at most about one second (`roamer_mcap info --recover` reads such a file).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <thread>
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

int Run(const Options& o) {
  const std::string &out = o.out, &topics_arg = o.topics, &profiles = o.profiles;
  const int domain = o.domain;
  const double duration_s = o.duration_s;
  std::vector<const record::TopicInfo*> topics;
  if (topics_arg == "all") {
    for (const auto& t : record::KnownTopics()) topics.push_back(&t);
  } else {
    for (const auto& name : Split(topics_arg)) {
      const record::TopicInfo* t = record::FindTopic(name);
      if (!t) {
        std::fprintf(stderr, "roamer_record: unknown topic '%s' (see --help)\n", name.c_str());
        return 2;
      }
      bool dup = false;
      for (auto* have : topics) dup |= have == t;
      if (!dup) topics.push_back(t);
    }
  }
  if (topics.empty()) {
    std::fprintf(stderr, "roamer_record: no topics\n");
    return 2;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  auto writer = mcap::McapWriter::OpenFile(out);
  if (!writer) {
    std::fprintf(stderr, "roamer_record: %s\n", writer.reason.c_str());
    return 1;
  }
  std::mutex mu;  // guards the writer and the stats: every reader has its own listener thread
  std::map<std::string, uint16_t> schema_ids;
  std::vector<uint16_t> channel_ids;
  std::vector<TopicStats> stats(topics.size());
  for (const auto* t : topics) {
    if (!schema_ids.count(t->type_name)) {
      auto text = record::SchemaText(*t);
      if (!text) {
        std::fprintf(stderr, "roamer_record: schema of %s: %s\n", t->type_name.c_str(),
                     text.reason.c_str());
        return 1;
      }
      auto id = (*writer)->AddSchema(t->type_name, "omgidl", *text);
      if (!id) {
        std::fprintf(stderr, "roamer_record: %s\n", id.reason.c_str());
        return 1;
      }
      schema_ids[t->type_name] = *id;
    }
    auto ch = (*writer)->AddChannel(schema_ids[t->type_name], t->topic, "cdr");
    if (!ch) {
      std::fprintf(stderr, "roamer_record: %s\n", ch.reason.c_str());
      return 1;
    }
    channel_ids.push_back(*ch);
  }

  std::unique_ptr<transport::Participant> participant;
  std::vector<std::unique_ptr<record::RawSubscription>> subs;
  try {
    transport::ParticipantOptions po;
    po.name = "roamer_record";
    po.profiles_file = profiles;
    if (domain >= 0) {
      // An explicit --domain wins over ROAMER_DOMAIN_ID (which the transport otherwise prefers).
      setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
      po.domain_id = domain;
    }
    participant = transport::Participant::Create(po);
    for (size_t k = 0; k < topics.size(); ++k) {
      const uint16_t channel = channel_ids[k];
      TopicStats* st = &stats[k];
      subs.push_back(topics[k]->subscribe(
          *participant, [&mu, &writer, channel, st](const record::RawSample& s) {
            mcap::OutgoingMessage m;
            m.channel_id = channel;
            m.sequence = s.seq;
            m.log_time_ns = static_cast<uint64_t>(std::max<int64_t>(0, s.reception_ns));
            m.publish_time_ns = static_cast<uint64_t>(std::max<int64_t>(0, s.stamp_ns));
            m.data = s.cdr;
            m.size = s.size;
            std::lock_guard<std::mutex> lock(mu);
            if (s.stamp_ns < 0) ++st->negative_stamps;
            if ((*writer)->WriteMessage(m)) {
              ++st->written;
            } else {
              ++st->write_errors;
            }
          }));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_record: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "roamer_record: recording %zu topic(s) on domain %d to %s\n", topics.size(),
               participant->domain_id(), out.c_str());

  const auto start = std::chrono::steady_clock::now();
  auto last_flush = start;
  int rc = 0;
  while (!g_stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto now = std::chrono::steady_clock::now();
    if (duration_s > 0 && std::chrono::duration<double>(now - start).count() >= duration_s) break;
    if (now - last_flush >= std::chrono::seconds(1)) {
      last_flush = now;
      std::lock_guard<std::mutex> lock(mu);
      if (Status s = (*writer)->FlushChunk(); !s) {
        std::fprintf(stderr, "roamer_record: %s\n", s.reason.c_str());
        rc = 1;
        break;
      }
    }
  }
  subs.clear();  // no callback runs after this
  participant.reset();
  Status closed;
  {
    std::lock_guard<std::mutex> lock(mu);
    closed = (*writer)->Close();
  }
  if (!closed) {
    std::fprintf(stderr, "roamer_record: closing %s: %s\n", out.c_str(), closed.reason.c_str());
    return 1;
  }
  uint64_t total = 0;
  for (size_t k = 0; k < topics.size(); ++k) {
    std::fprintf(stderr, "  %-24s %8llu messages", topics[k]->topic.c_str(),
                 static_cast<unsigned long long>(stats[k].written));
    if (stats[k].write_errors)
      std::fprintf(stderr, "  (%llu write errors)",
                   static_cast<unsigned long long>(stats[k].write_errors));
    if (stats[k].negative_stamps)
      std::fprintf(stderr, "  (%llu negative stamps stored as 0)",
                   static_cast<unsigned long long>(stats[k].negative_stamps));
    std::fprintf(stderr, "\n");
    total += stats[k].written;
    if (stats[k].write_errors) rc = 1;
  }
  std::fprintf(stderr, "roamer_record: wrote %llu messages to %s\n",
               static_cast<unsigned long long>(total), out.c_str());
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Subscribes to ROAMER topics and writes them to an MCAP file.", "roamer_record"};
  AddOptions(app, &o);
  if (auto code = cli::Parse(app, argc, argv, 2)) return *code;
  return Run(o);
}
