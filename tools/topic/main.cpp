// roamer_topic: the `ros2 topic` of this system.
//   roamer_topic list [--domain N] [--wait S]          topics seen on the domain (writers and readers)
//   roamer_topic echo TOPIC [--domain N] [--count K] [--timeout S]   print messages, one per line
//   roamer_topic hz TOPIC [--domain N] [--window S] [--timeout S]     print the message rate
// The domain defaults to ROAMER_DOMAIN_ID (or 0).
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "printers.h"
#include "roamer/cli/cli.h"
#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/EstimatorStatusPubSubTypes.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"

using namespace roamer;
namespace fdds = eprosima::fastdds::dds;

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

struct Options {
  std::string cmd, topic;
  int domain = -1;
  long count = -1;
  double timeout_s = -1.0;
  double wait_s = 2.0;
  double window_s = 2.0;
};

void AddOptions(CLI::App& app, Options* o) {
  app.require_subcommand(1);
  auto domain = [o](CLI::App* sub) {
    sub->add_option("--domain", o->domain, "DDS domain (default: ROAMER_DOMAIN_ID or 0)")->check(cli::kDomainId);
  };
  auto* list = app.add_subcommand("list", "topics seen on the domain (writers and readers)");
  domain(list);
  list->add_option("--wait", o->wait_s, "discovery time [s]")->capture_default_str()->check(cli::kPositive);
  list->callback([o] { o->cmd = "list"; });
  auto* echo = app.add_subcommand("echo", "print messages, one per line");
  echo->add_option("topic", o->topic, "topic name, e.g. roamer/state")->required();
  domain(echo);
  echo->add_option("--count", o->count, "stop after K messages")->check(cli::kUnsigned & CLI::Range(1L, 1000000000L));
  echo->add_option("--timeout", o->timeout_s, "give up after S seconds (exit 3 if nothing came)")
      ->check(cli::kPositive);
  echo->callback([o] { o->cmd = "echo"; });
  auto* hz = app.add_subcommand("hz", "print the message rate");
  hz->add_option("topic", o->topic, "topic name")->required();
  domain(hz);
  hz->add_option("--window", o->window_s, "rate window [s]")->capture_default_str()->check(cli::kPositive);
  hz->add_option("--timeout", o->timeout_s, "stop after S seconds")->check(cli::kPositive);
  hz->callback([o] { o->cmd = "hz"; });
}

class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(mu);
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER)
    {
      writers[info.info.topicName().to_string()].insert(info.info.typeName().to_string());
      ++writer_count[info.info.topicName().to_string()];
    }
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(mu);
    if (info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER)
    {
      readers[info.info.topicName().to_string()].insert(info.info.typeName().to_string());
      ++reader_count[info.info.topicName().to_string()];
    }
  }
  std::mutex mu;
  std::map<std::string, std::set<std::string>> writers, readers;
  std::map<std::string, int> writer_count, reader_count;
};

bool Expired(std::chrono::steady_clock::time_point t0, double timeout_s) {
  return timeout_s > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s;
}

template <typename PubSubT>
int Subscribe(transport::Participant& p, const Options& o, const char* profile) {
  using Msg = typename PubSubT::type;
  std::mutex mu;
  std::deque<int64_t> arrivals;
  std::atomic<long> n{0};
  const bool echo = o.cmd == "echo";
  auto reader = p.CreateReader<PubSubT>(o.topic, profile, [&](const Msg& m, const transport::SampleMeta& meta) {
    if (echo) {
      if (o.count >= 0 && n.load() >= o.count) return;
      std::printf("%s\n", topic::Print(m).c_str());
      std::fflush(stdout);
    } else {
      std::lock_guard<std::mutex> l(mu);
      arrivals.push_back(meta.reception_ns);
    }
    n.fetch_add(1);
  });
  const auto t0 = std::chrono::steady_clock::now();
  auto next_report = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(o.window_s));
  while (!g_stop.load() && !Expired(t0, o.timeout_s)) {
    if (echo && o.count >= 0 && n.load() >= o.count) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!echo && std::chrono::steady_clock::now() >= next_report) {
      std::lock_guard<std::mutex> l(mu);
      const int64_t now = transport::HostNowNs();
      while (!arrivals.empty() && arrivals.front() < now - static_cast<int64_t>(o.window_s * 1e9)) arrivals.pop_front();
      double max_gap_ms = 0.0;
      for (size_t i = 1; i < arrivals.size(); ++i)
        max_gap_ms = std::max(max_gap_ms, (arrivals[i] - arrivals[i - 1]) * 1e-6);
      std::printf("%s: %.1f Hz over %.1f s (%zu msgs, max gap %.1f ms)\n", o.topic.c_str(),
                  arrivals.size() / o.window_s, o.window_s, arrivals.size(), max_gap_ms);
      std::fflush(stdout);
      next_report += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(o.window_s));
    }
  }
  reader->Close();
  if (echo && n.load() == 0) {
    std::fprintf(stderr, "roamer_topic: no message on %s within %.1f s\n", o.topic.c_str(), o.timeout_s);
    return 3;
  }
  return 0;
}

int Run(const Options& o) {
  try {
    if (o.domain >= 0) ::setenv("ROAMER_DOMAIN_ID", std::to_string(o.domain).c_str(), 1);
    transport::ParticipantOptions po;
    po.name = "roamer_topic";
    po.discover_all_endpoints = true;  // `list` must see topics it has no reader or writer on
    auto p = transport::Participant::Create(po);
    if (o.cmd == "list") {
      DiscoveryListener listener;
      p->raw()->set_listener(&listener, fdds::StatusMask::none());
      const auto t0 = std::chrono::steady_clock::now();
      while (!g_stop.load() && !Expired(t0, o.wait_s)) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      p->raw()->set_listener(nullptr);
      std::lock_guard<std::mutex> l(listener.mu);
      std::set<std::string> topics;
      for (const auto& [t, _] : listener.writers) topics.insert(t);
      for (const auto& [t, _] : listener.readers) topics.insert(t);
      for (const auto& t : topics) {
        std::string types;
        for (const auto& ty : listener.writers[t]) types += ty + " ";
        for (const auto& ty : listener.readers[t]) if (!listener.writers[t].count(ty)) types += ty + " ";
        std::printf("%-28s %-30s writers:%d readers:%d\n", t.c_str(), types.c_str(),
                    listener.writer_count[t], listener.reader_count[t]);
      }
      return 0;
    }
    const char* type = transport::TypeOfTopic(o.topic.c_str());
    if (!type) {
      std::fprintf(stderr, "roamer_topic: unknown topic '%s' (see README, Topics)\n", o.topic.c_str());
      return 1;
    }
    const std::string t = type;
    if (t == "roamer::msg::Imu") return Subscribe<msg::ImuPubSubType>(*p, o, transport::kImuReader);
    if (t == "roamer::msg::RadarVelocity") return Subscribe<msg::RadarVelocityPubSubType>(*p, o, transport::kRadarReader);
    if (t == "roamer::msg::LidarOdometry") return Subscribe<msg::LidarOdometryPubSubType>(*p, o, transport::kLidarReader);
    if (t == "roamer::msg::State") return Subscribe<msg::StatePubSubType>(*p, o, transport::kStateReader);
    if (t == "roamer::msg::SensorStatus") return Subscribe<msg::SensorStatusPubSubType>(*p, o, transport::kStatusReader);
    if (t == "roamer::msg::ServiceHealth") return Subscribe<msg::ServiceHealthPubSubType>(*p, o, transport::kHealthReader);
    if (t == "roamer::msg::EstimatorStatus")
      return Subscribe<msg::EstimatorStatusPubSubType>(*p, o, transport::kEstimatorStatusReader);
    std::fprintf(stderr, "roamer_topic: no printer for %s\n", type);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_topic: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"The `ros2 topic` of this system: list, echo, hz.", "roamer_topic"};
  AddOptions(app, &o);
  if (auto code = cli::Parse(app, argc, argv, 1)) return *code;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return Run(o);
}
