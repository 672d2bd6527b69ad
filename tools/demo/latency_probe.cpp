// roamer_latency_probe: end-to-end latency of the estimator as a subscriber on the IMU's host sees
// it. For every State (stamped with the IMU sample it was propagated to) the latency is
//
//   State arrival at the probe − publish_stamp_ns of the IMU sample with the same stamp,
//
// both on this host's clock when the probe runs on the IMU reader's host, whatever host the
// smoother runs on. Writes PREFIX.csv (imu_stamp_ns,latency_us) and prints one JSON line with the
// count and p50/p90/p99/max [ms], until SIGINT/SIGTERM or --seconds; --skip S ignores the first S
// seconds (discovery, initialisation).
//
//   roamer_latency_probe --out PREFIX [--seconds S] [--skip S]
#include <algorithm>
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

#include "roamer/transport/dds.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

double Percentile(std::vector<int64_t> v, double q) {
  if (v.empty()) return -1.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k] * 1e-6;
}
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::string out;
  double seconds = -1.0, skip_s = 0.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    else if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--skip")) skip_s = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: roamer_latency_probe --out PREFIX [--seconds S] [--skip S]\n");
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "usage: roamer_latency_probe --out PREFIX [--seconds S] [--skip S]\n");
    return 2;
  }
  FILE* csv = std::fopen((out + ".csv").c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "roamer_latency_probe: cannot write %s.csv\n", out.c_str());
    return 1;
  }
  std::fprintf(csv, "imu_stamp_ns,latency_us\n");
  std::mutex mu;
  std::map<int64_t, int64_t> imu_publish_ns;  // IMU stamp → its publish time (this host's clock)
  std::vector<int64_t> latencies_ns;
  uint64_t unmatched = 0;
  const int64_t start_ns = roamer::transport::HostNowNs();
  const int64_t measure_from_ns = start_ns + static_cast<int64_t>(skip_s * 1e9);
  try {
    roamer::transport::ParticipantOptions po;
    po.name = "roamer_latency_probe";
    auto p = roamer::transport::Participant::Create(po);
    auto imu = p->CreateReader<roamer::msg::ImuPubSubType>(
        roamer::transport::kTopicImu, roamer::transport::kImuReader,
        [&](const roamer::msg::Imu& m, const roamer::transport::SampleMeta&) {
          std::lock_guard<std::mutex> l(mu);
          imu_publish_ns[m.header().stamp_ns()] = m.header().publish_stamp_ns();
          // Keep 30 s of samples: a State later than that counts as unmatched, not as a latency.
          while (imu_publish_ns.size() > 12000) imu_publish_ns.erase(imu_publish_ns.begin());
        });
    auto state = p->CreateReader<roamer::msg::StatePubSubType>(
        roamer::transport::kTopicState, roamer::transport::kStateReader,
        [&](const roamer::msg::State& s, const roamer::transport::SampleMeta& meta) {
          if (s.mode() == roamer::msg::MODE_INITIALISING || meta.reception_ns < measure_from_ns) return;
          std::lock_guard<std::mutex> l(mu);
          auto it = imu_publish_ns.find(s.header().stamp_ns());
          if (it == imu_publish_ns.end()) {
            ++unmatched;
            return;
          }
          const int64_t lat = meta.reception_ns - it->second;
          latencies_ns.push_back(lat);
          std::fprintf(csv, "%lld,%lld\n", static_cast<long long>(it->first), static_cast<long long>(lat / 1000));
        });
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (seconds > 0 && (roamer::transport::HostNowNs() - start_ns) * 1e-9 > seconds) break;
    }
    state->Close();
    imu->Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roamer_latency_probe: %s\n", e.what());
    return 1;
  }
  std::fclose(csv);
  std::lock_guard<std::mutex> l(mu);
  std::printf("{\"states\": %zu, \"unmatched\": %llu, \"p50_ms\": %.3f, \"p90_ms\": %.3f, \"p99_ms\": %.3f, "
              "\"max_ms\": %.3f}\n",
              latencies_ns.size(), static_cast<unsigned long long>(unmatched), Percentile(latencies_ns, 0.5),
              Percentile(latencies_ns, 0.9), Percentile(latencies_ns, 0.99), Percentile(latencies_ns, 1.0));
  return 0;
}
