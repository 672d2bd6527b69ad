#pragma once
// WriterTracker: which writers have been heard from recently, per key (a service name or a
// topic). Two live writers under one key whose activity overlaps in time are two instances of
// one service, or two sources of one sensor stream; the service skeleton and the supervisor
// report them on health. A writer that replaced another (a service killed and restarted: the
// new one's first sample after the old one's last) is no duplicate, even while the old one is
// still within its stale time. No DDS: writers are identified by an opaque 64-bit id
// (transport::SampleMeta::writer_id).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace roamer::service {

class WriterTracker {
 public:
  /// A writer under `key` is live until `stale_ns` after its last sample.
  explicit WriterTracker(int64_t stale_ns) : stale_ns_(stale_ns) {}

  /// A sample from writer `id` under `key` arrived at `now_ns`; `detail` (e.g. "pid 1234") is
  /// kept for reports.
  void Seen(const std::string& key, uint64_t id, int64_t now_ns, const std::string& detail = "") {
    Entry& e = keys_[key][id];
    if (e.first_ns == 0) e.first_ns = now_ns;
    e.last_ns = now_ns;
    e.detail = detail;
  }
  /// The writer said goodbye (a service's STOPPING heartbeat): no longer live.
  void Gone(const std::string& key, uint64_t id) {
    auto it = keys_.find(key);
    if (it == keys_.end()) return;
    it->second.erase(id);
    if (it->second.empty()) keys_.erase(it);
  }
  /// Live writers under `key` at `now_ns` (optionally excluding `self`).
  int Live(const std::string& key, int64_t now_ns, uint64_t self = 0) const {
    int n = 0;
    auto it = keys_.find(key);
    if (it == keys_.end()) return 0;
    for (const auto& [id, e] : it->second)
      if (id != self && now_ns - e.last_ns <= stale_ns_) ++n;
    return n;
  }
  /// Details of the live writers under `key`, excluding `self`.
  std::vector<std::string> LiveDetails(const std::string& key, int64_t now_ns, uint64_t self = 0) const {
    std::vector<std::string> out;
    auto it = keys_.find(key);
    if (it == keys_.end()) return out;
    for (const auto& [id, e] : it->second)
      if (id != self && now_ns - e.last_ns <= stale_ns_) out.push_back(e.detail);
    return out;
  }
  /// Live writers under `key` that were active while another live one was: [first, last] of
  /// their samples overlap. 0 or at least 2.
  int Concurrent(const std::string& key, int64_t now_ns) const {
    auto it = keys_.find(key);
    if (it == keys_.end()) return 0;
    int n = 0;
    for (const auto& [id, e] : it->second) {
      if (now_ns - e.last_ns > stale_ns_) continue;
      for (const auto& [other_id, o] : it->second) {
        if (other_id != id && now_ns - o.last_ns <= stale_ns_ && e.last_ns >= o.first_ns && o.last_ns >= e.first_ns) {
          ++n;
          break;
        }
      }
    }
    return n;
  }
  /// Keys with concurrent writers (Concurrent >= 2).
  std::vector<std::string> Duplicated(int64_t now_ns) const {
    std::vector<std::string> out;
    for (const auto& [key, ids] : keys_)
      if (Concurrent(key, now_ns) >= 2) out.push_back(key);
    return out;
  }
  /// Forgets writers silent for longer than the stale time (bounds the memory).
  void Prune(int64_t now_ns) {
    for (auto k = keys_.begin(); k != keys_.end();) {
      for (auto w = k->second.begin(); w != k->second.end();)
        w = now_ns - w->second.last_ns > stale_ns_ ? k->second.erase(w) : std::next(w);
      k = k->second.empty() ? keys_.erase(k) : std::next(k);
    }
  }

 private:
  struct Entry {
    int64_t first_ns = 0;
    int64_t last_ns = 0;
    std::string detail;
  };
  int64_t stale_ns_;
  std::map<std::string, std::map<uint64_t, Entry>> keys_;
};

}  // namespace roamer::service
