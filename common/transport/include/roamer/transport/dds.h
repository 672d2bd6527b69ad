#pragma once
// Fast DDS transport: one participant per process, created from the XML profile file, with typed
// writers and readers whose QoS comes from named XML profiles (deploy/profiles/roamer_profiles.xml).
//
//   auto p = Participant::Create({.name = "radar_driver"});          // domain from ROAMER_DOMAIN_ID
//   auto w = p->CreateWriter<roamer::msg::RadarVelocityPubSubType>(kTopicRadarVelocity, kRadarWriter);
//   auto r = p->CreateReader<roamer::msg::ImuPubSubType>(kTopicImu, kImuReader,
//       [](const roamer::msg::Imu& m, const SampleMeta& meta) { ... });   // on a listener thread
//
// Domain id: ROAMER_DOMAIN_ID (if set) overrides the configured one, so tests and the demo can
// isolate themselves on a private domain without editing config files.
// Participant profile: ROAMER_DDS_PROFILE (default `simple`) picks participant_<name>.xml beside the
// profiles file; a profile with the DDS-Security plugins (`secure`) takes its identity files from
// the environment (security.h) and refuses to start without valid ones.
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace roamer::transport {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  std::string name = "roamer";           ///< participant name (shows in discovery)
  std::string profiles_file;             ///< empty: ResolveProfilesFile("")
  /// empty: the profile ROAMER_DDS_PROFILE selects (participant_profile.h); else a profile of the QoS file
  std::string participant_profile;
  int domain_id = 0;                     ///< overridden by ROAMER_DOMAIN_ID if set
  std::string identity;                  ///< security identity; empty: `name` (ROAMER_SEC_IDENTITY overrides)
  /// A discovery-server client receives only the endpoints of topics it uses itself; true makes it a
  /// SUPER_CLIENT, which receives all of them (tools that list the system, e.g. roamer_topic list).
  bool discover_all_endpoints = false;
};

/// Profiles file: explicit path, else $ROAMER_PROFILES, else the installed one, else the source tree's.
std::string ResolveProfilesFile(const std::string& configured);
/// Domain: $ROAMER_DOMAIN_ID if set (0..232), else `configured`. Throws TransportError if invalid.
int ResolveDomainId(int configured);
/// Host wall-clock now [ns since epoch] (CLOCK_REALTIME), the clock all stamps are mapped to.
int64_t HostNowNs();

/// Metadata of a received sample.
struct SampleMeta {
  int64_t source_timestamp_ns = 0;   ///< writer's time of write
  int64_t reception_ns = 0;          ///< host time the callback ran
  uint64_t writer_id = 0;            ///< GuidDigest of the writer's GUID: one value per writer
};

/// A 64-bit digest (FNV-1a) of a GUID's 16 bytes: tells writers apart without carrying GUIDs.
uint64_t GuidDigest(const eprosima::fastrtps::rtps::GUID_t& guid);

/// QoS events a reader reports (deadline misses, liveliness changes, matches).
struct ReaderEvents {
  std::function<void(uint32_t total_missed)> on_deadline_missed;
  std::function<void(int32_t alive_count, int32_t not_alive_count)> on_liveliness_changed;
  std::function<void(int32_t matched_writers)> on_matched;
};

class Participant;

/// Seconds → a Fast DDS duration (negative → 0).
eprosima::fastrtps::Duration_t ToDuration(double seconds);

/// A typed writer; Write() fills nothing in the message (the caller owns the header).
template <typename PubSubT>
class Writer {
 public:
  using Msg = typename PubSubT::type;
  Writer(eprosima::fastdds::dds::Publisher* pub, eprosima::fastdds::dds::DataWriter* w)
      : publisher_(pub), writer_(w) {}
  ~Writer() {
    if (writer_) publisher_->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  /// Returns false if the middleware refused the sample (counted by the caller).
  bool Write(Msg& msg) { return writer_->write(&msg); }
  int32_t MatchedReaders() const {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return st.current_count;
  }
  /// GuidDigest of this writer (what readers see as SampleMeta::writer_id).
  uint64_t Id() const { return GuidDigest(writer_->guid()); }
  /// Blocks until every matched reliable reader acknowledged every sample written so far, or
  /// `timeout_s` passed; true if all were acknowledged (always true for a best-effort writer).
  [[nodiscard]] bool WaitForAcknowledgments(double timeout_s) {
    return writer_->wait_for_acknowledgments(ToDuration(timeout_s)) == ReturnCode_t::RETCODE_OK;
  }

 private:
  eprosima::fastdds::dds::Publisher* publisher_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

/// A typed reader delivering samples to a callback on the middleware's listener thread.
template <typename PubSubT>
class Reader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Msg = typename PubSubT::type;
  using Callback = std::function<void(const Msg&, const SampleMeta&)>;

  Reader(Callback cb, ReaderEvents events) : cb_(std::move(cb)), events_(std::move(events)) {}
  ~Reader() override { Close(); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  void Attach(eprosima::fastdds::dds::Subscriber* sub, eprosima::fastdds::dds::DataReader* r) {
    subscriber_ = sub;
    reader_ = r;
  }
  /// Stops callbacks; safe to call twice.
  void Close() {
    if (reader_) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
      reader_ = nullptr;
    }
  }
  uint64_t received() const { return received_.load(); }
  /// Writers this reader has matched, seen from the reader's side: a sample from a writer the
  /// reader has not yet matched is not delivered, so "the writer matched a reader" is not enough
  /// before a volatile burst starts.
  int32_t MatchedWriters() const {
    if (!reader_) return 0;
    eprosima::fastdds::dds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count;
  }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      SampleMeta meta;
      meta.source_timestamp_ns = static_cast<int64_t>(info.source_timestamp.seconds()) * 1000000000LL +
                                 info.source_timestamp.nanosec();
      meta.reception_ns = HostNowNs();
      meta.writer_id = GuidDigest(info.sample_identity.writer_guid());
      received_.fetch_add(1);
      if (cb_) cb_(sample_, meta);
    }
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& st) override {
    if (events_.on_deadline_missed) events_.on_deadline_missed(st.total_count);
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& st) override {
    if (events_.on_liveliness_changed) events_.on_liveliness_changed(st.alive_count, st.not_alive_count);
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& st) override {
    if (events_.on_matched) events_.on_matched(st.current_count);
  }

 private:
  Callback cb_;
  ReaderEvents events_;
  Msg sample_;
  std::atomic<uint64_t> received_{0};
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

/// One DomainParticipant with one publisher and one subscriber; topics and types registered on use.
class Participant {
 public:
  /// Loads the profiles file and creates the participant; throws TransportError naming the cause.
  static std::unique_ptr<Participant> Create(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <typename PubSubT>
  std::unique_ptr<Writer<PubSubT>> CreateWriter(const std::string& topic, const std::string& qos_profile) {
    eprosima::fastdds::dds::Topic* t = GetTopic(topic, [] { return new PubSubT(); });
    auto* w = publisher_->create_datawriter_with_profile(t, qos_profile);
    if (!w) throw TransportError("cannot create writer on '" + topic + "' with profile '" + qos_profile + "' " +
                                 RefusalHint("publish"));
    return std::make_unique<Writer<PubSubT>>(publisher_, w);
  }

  template <typename PubSubT>
  std::unique_ptr<Reader<PubSubT>> CreateReader(const std::string& topic, const std::string& qos_profile,
                                                typename Reader<PubSubT>::Callback cb,
                                                ReaderEvents events = {}) {
    eprosima::fastdds::dds::Topic* t = GetTopic(topic, [] { return new PubSubT(); });
    auto reader = std::make_unique<Reader<PubSubT>>(std::move(cb), std::move(events));
    auto* r = subscriber_->create_datareader_with_profile(t, qos_profile, reader.get(),
                                                          eprosima::fastdds::dds::StatusMask::all());
    if (!r) throw TransportError("cannot create reader on '" + topic + "' with profile '" + qos_profile + "' " +
                                 RefusalHint("subscribe to"));
    reader->Attach(subscriber_, r);
    return reader;
  }

  /// Blocks until every reliable writer of this participant is acknowledged by its matched
  /// readers, or `timeout_s` passed; true if all were. A clean stop calls it so that the last
  /// samples are not lost when the participant is deleted.
  [[nodiscard]] bool WaitForAcknowledgments(double timeout_s);

  int domain_id() const { return domain_id_; }
  /// True if the participant runs with the DDS-Security plugins.
  bool secure() const { return secure_; }
  const std::string& profiles_file() const { return profiles_file_; }
  /// The participant profile and the site values applied to it (for the start-up log).
  const std::string& participant_summary() const { return participant_summary_; }
  eprosima::fastdds::dds::DomainParticipant* raw() { return participant_; }

 private:
  Participant() = default;
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& topic,
                                          const std::function<eprosima::fastdds::dds::TopicDataType*()>& make);

  std::mutex mu_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  // Why a writer or reader was refused: a missing QoS profile, or (secure) no permission.
  std::string RefusalHint(const std::string& verb) const {
    if (secure_) return "(does the permissions of identity '" + identity_ + "' allow it to " + verb + " this topic?)";
    return "(is the profile in " + profiles_file_ + "?)";
  }

  std::string profiles_file_;
  std::string participant_summary_;
  int domain_id_ = 0;
  bool secure_ = false;
  std::string identity_;
};

}  // namespace roamer::transport
