// roamer_mcap: look into and replay MCAP recordings.
//   roamer_mcap info FILE [--recover]
//       profile, library, chunks, time range, and per topic: type, encoding, count, rate.
//   roamer_mcap replay FILE [--domain N] [--rate X] [--topics a,b] [--wait-subscribers S]
//   [--profiles XML]
//       publishes the recorded messages back onto a DDS domain, paced by their log times divided
//       by X (default 1; 0 = as fast as possible). Channels whose topic or schema is not one of
//       ours are skipped with a note; a payload that does not decode as its type is dropped and
//       counted.
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>

#include "roamer/cli/cli.h"
#include "roamer/mcap/reader.h"
#include "topic_registry.h"

using namespace roamer;

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

std::string FormatTime(uint64_t ns) {
  const time_t secs = static_cast<time_t>(ns / 1000000000ull);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S", &tm);
  char out[96];
  std::snprintf(out, sizeof(out), "%s.%03u UTC (%.9f s)", buf,
                static_cast<unsigned>((ns / 1000000ull) % 1000), ns * 1e-9);
  return out;
}

int Info(const std::string& path, bool recover) {
  mcap::ReaderOptions o;
  o.recover_truncated = recover;
  auto r = mcap::McapReader::Open(path, o);
  if (!r) {
    std::fprintf(stderr, "roamer_mcap: %s\n", r.reason.c_str());
    if (!recover && r.reason.find("truncated") != std::string::npos)
      std::fprintf(stderr, "roamer_mcap: `roamer_mcap info %s --recover` reads the complete part\n",
                   path.c_str());
    return 1;
  }
  std::printf("file:      %s\n", path.c_str());
  std::printf("library:   %s\n", r->library().c_str());
  std::printf("profile:   \"%s\"\n", r->profile().c_str());
  std::printf("chunks:    %" PRIu64 "   summary: %s\n", r->chunk_count(),
              r->has_summary() ? "yes" : "no");
  if (r->truncated()) std::printf("TRUNCATED: %s\n", r->truncation_note().c_str());
  const auto& msgs = r->messages();
  std::printf("messages:  %zu\n", msgs.size());
  if (!msgs.empty()) {
    const uint64_t t0 = msgs.front().log_time_ns, t1 = msgs.back().log_time_ns;
    std::printf("start:     %s\nend:       %s\nduration:  %.3f s\n", FormatTime(t0).c_str(),
                FormatTime(t1).c_str(), (t1 - t0) * 1e-9);
  }
  std::printf("\n%-24s %-28s %-8s %10s %10s\n", "topic", "schema", "encoding", "messages",
              "rate_hz");
  for (const auto& t : r->Topics()) {
    const double span = (t.last_log_time_ns - t.first_log_time_ns) * 1e-9;
    const double hz = (t.message_count > 1 && span > 0) ? (t.message_count - 1) / span : 0.0;
    std::printf("%-24s %-28s %-8s %10" PRIu64 " %10.2f\n", t.topic.c_str(),
                t.schema_name.empty() ? "-" : t.schema_name.c_str(), t.message_encoding.c_str(),
                t.message_count, hz);
  }
  return 0;
}

int Replay(const std::string& path, int domain, double rate, const std::string& topics_arg,
           double wait_s, const std::string& profiles) {
  auto r = mcap::McapReader::Open(path);
  if (!r) {
    std::fprintf(stderr, "roamer_mcap: %s\n", r.reason.c_str());
    return 1;
  }
  std::map<std::string, bool> wanted;
  if (!topics_arg.empty() && topics_arg != "all") {
    size_t start = 0;
    while (start <= topics_arg.size()) {
      size_t comma = topics_arg.find(',', start);
      std::string t =
          topics_arg.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!t.empty()) wanted[t] = true;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  std::unique_ptr<transport::Participant> participant;
  std::map<uint16_t, std::unique_ptr<record::RawPublisher>> pubs;
  std::map<uint16_t, const record::TopicInfo*> infos;
  try {
    transport::ParticipantOptions po;
    po.name = "roamer_mcap_replay";
    po.profiles_file = profiles;
    if (domain >= 0) {
      setenv("ROAMER_DOMAIN_ID", std::to_string(domain).c_str(), 1);
      po.domain_id = domain;
    }
    participant = transport::Participant::Create(po);
    for (const auto& [id, ch] : r->channels()) {
      if (!wanted.empty() && !wanted.count(ch.topic)) continue;
      const record::TopicInfo* info = record::FindTopic(ch.topic);
      auto schema = r->schemas().find(ch.schema_id);
      if (!info) {
        std::fprintf(stderr, "roamer_mcap: skipping channel '%s': not a ROAMER topic\n",
                     ch.topic.c_str());
        continue;
      }
      if (ch.message_encoding != "cdr" || schema == r->schemas().end() ||
          schema->second.name != info->type_name) {
        std::fprintf(stderr, "roamer_mcap: skipping channel '%s': expected cdr-encoded %s\n",
                     ch.topic.c_str(), info->type_name.c_str());
        continue;
      }
      pubs[id] = info->advertise(*participant);
      infos[id] = info;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_mcap: %s\n", e.what());
    return 1;
  }
  for (const auto& [topic, unused] : wanted) {
    bool found = false;
    for (const auto& [id, info] : infos) found |= info->topic == topic;
    if (!found)
      std::fprintf(stderr, "roamer_mcap: topic '%s' is not in %s\n", topic.c_str(), path.c_str());
  }
  if (pubs.empty()) {
    std::fprintf(stderr, "roamer_mcap: nothing to replay\n");
    return 1;
  }
  // Discovery takes a moment: without this the first messages go to nobody. Wait until every
  // writer has a reader (a recorder subscribes to all), or the timeout.
  const auto wait_until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (!g_stop.load() && std::chrono::steady_clock::now() < wait_until) {
    bool all = true;
    for (const auto& [id, p] : pubs) all &= p->MatchedReaders() > 0;
    if (all) {
      // A writer sees the match before the reader has finished matching the writer; a reliable
      // volatile sample written in between is lost (seen: first IMU sample missing in 1 of 5
      // runs). Give the other side a moment.
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::fprintf(stderr, "roamer_mcap: replaying %s on domain %d at rate %g\n", path.c_str(),
               participant->domain_id(), rate);
  std::map<uint16_t, uint64_t> sent, dropped;
  const auto& msgs = r->messages();
  const auto wall0 = std::chrono::steady_clock::now();
  const uint64_t log0 = msgs.empty() ? 0 : msgs.front().log_time_ns;
  for (const auto& m : msgs) {
    if (g_stop.load()) break;
    auto p = pubs.find(m.channel_id);
    if (p == pubs.end()) continue;
    if (rate > 0) {
      const auto due =
          wall0 + std::chrono::nanoseconds(static_cast<int64_t>((m.log_time_ns - log0) / rate));
      std::this_thread::sleep_until(due);
    }
    if (Status s = p->second->Publish(m.data, m.size); s) {
      ++sent[m.channel_id];
    } else {
      if (dropped[m.channel_id]++ == 0)
        std::fprintf(stderr, "roamer_mcap: %s message at offset %" PRIu64 " dropped: %s\n",
                     infos[m.channel_id]->topic.c_str(), m.file_offset, s.reason.c_str());
    }
  }
  // Reliable writers deliver their last samples before the participant goes away (bounded).
  for (const auto& [id, p] : pubs)
    if (!p->WaitForAcknowledgments(5.0))
      std::fprintf(stderr, "roamer_mcap: %s: not every message was acknowledged within 5 s\n",
                   infos[id]->topic.c_str());
  for (const auto& [id, info] : infos)
    std::fprintf(stderr, "  %-24s %8" PRIu64 " sent %8" PRIu64 " dropped\n", info->topic.c_str(),
                 sent[id], dropped[id]);
  pubs.clear();
  participant.reset();
  return 0;
}

struct Options {
  std::string cmd, file, topics, profiles;
  bool recover = false;
  int domain = -1;
  double rate = 1.0, wait_s = 2.0;
};

void AddOptions(CLI::App& app, Options* o) {
  app.require_subcommand(1);
  auto* info = app.add_subcommand("info", "profile, library, chunks, time range and per topic: type, encoding, count, rate");
  info->add_option("file", o->file, "MCAP file")->required();
  info->add_flag("--recover", o->recover, "read the complete part of a file that ends early");
  info->callback([o] { o->cmd = "info"; });
  auto* replay = app.add_subcommand("replay", "publish the recorded messages back onto a DDS domain");
  replay->add_option("file", o->file, "MCAP file")->required();
  replay->add_option("--domain", o->domain, "DDS domain (wins over ROAMER_DOMAIN_ID)")->check(cli::kDomainId);
  replay->add_option("--rate", o->rate, "speed factor on the log times (0 = as fast as possible)")
      ->capture_default_str()
      ->check(cli::kNonNegative);
  replay->add_option("--topics", o->topics, "comma-separated topics to replay (default: all of ours)");
  replay->add_option("--wait-subscribers", o->wait_s, "wait this long for each writer's first reader [s]")
      ->capture_default_str()
      ->check(cli::kNonNegative);
  replay->add_option("--profiles", o->profiles, "Fast DDS XML profiles file");
  replay->callback([o] { o->cmd = "replay"; });
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Look into and replay MCAP recordings.", "roamer_mcap"};
  AddOptions(app, &o);
  if (auto code = cli::Parse(app, argc, argv, 2)) return *code;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (o.cmd == "info") return Info(o.file, o.recover);
  return Replay(o.file, o.domain, o.rate, o.topics, o.wait_s, o.profiles);
}
