#include "roamer/transport/dds.h"

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace roamer::transport {

namespace dds = eprosima::fastdds::dds;

namespace {
bool FileExists(const std::string& p) {
  struct stat st;
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
}  // namespace

int64_t HostNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

uint64_t GuidDigest(const eprosima::fastrtps::rtps::GUID_t& guid) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  auto mix = [&h](const uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  };
  mix(guid.guidPrefix.value, sizeof(guid.guidPrefix.value));
  mix(guid.entityId.value, sizeof(guid.entityId.value));
  return h;
}

eprosima::fastrtps::Duration_t ToDuration(double seconds) {
  if (!(seconds > 0.0)) return eprosima::fastrtps::Duration_t(0, 0);
  seconds = std::min(seconds, 1e6);  // a bound, not a forever: Duration_t seconds are int32
  const double whole = std::floor(seconds);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(whole),
                                        static_cast<uint32_t>((seconds - whole) * 1e9));
}

std::string ResolveProfilesFile(const std::string& configured) {
  if (!configured.empty()) {
    if (!FileExists(configured)) throw TransportError("profiles file not found: " + configured);
    return configured;
  }
  if (const char* env = std::getenv("ROAMER_PROFILES"); env && *env) {
    if (!FileExists(env)) throw TransportError(std::string("ROAMER_PROFILES file not found: ") + env);
    return env;
  }
  if (FileExists(ROAMER_INSTALLED_PROFILES)) return ROAMER_INSTALLED_PROFILES;
  if (FileExists(ROAMER_SOURCE_PROFILES)) return ROAMER_SOURCE_PROFILES;
  throw TransportError("no Fast DDS profiles file: set ROAMER_PROFILES or install roamer_profiles.xml");
}

int ResolveDomainId(int configured) {
  int id = configured;
  if (const char* env = std::getenv("ROAMER_DOMAIN_ID"); env && *env) {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(env, &end, 10);
    if (errno || *end || v < 0 || v > 232)
      throw TransportError(std::string("ROAMER_DOMAIN_ID must be an integer 0..232, got '") + env + "'");
    id = static_cast<int>(v);
  }
  if (id < 0 || id > 232) throw TransportError("domain id must be 0..232, got " + std::to_string(id));
  return id;
}

std::unique_ptr<Participant> Participant::Create(const ParticipantOptions& options) {
  std::unique_ptr<Participant> p(new Participant());
  p->profiles_file_ = ResolveProfilesFile(options.profiles_file);
  p->domain_id_ = ResolveDomainId(options.domain_id);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // Loading the same file twice reports duplicate profiles; load once per process.
  static std::mutex load_mu;
  static std::string loaded;
  {
    std::lock_guard<std::mutex> lock(load_mu);
    if (loaded != p->profiles_file_) {
      if (factory->load_XML_profiles_file(p->profiles_file_) != ReturnCode_t::RETCODE_OK)
        throw TransportError("cannot load Fast DDS profiles from " + p->profiles_file_);
      loaded = p->profiles_file_;
    }
  }
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK)
    throw TransportError("participant profile '" + options.participant_profile + "' not in " + p->profiles_file_);
  qos.name(options.name);
  p->participant_ = factory->create_participant(p->domain_id_, qos);
  if (!p->participant_)
    throw TransportError("cannot create participant on domain " + std::to_string(p->domain_id_));
  p->publisher_ = p->participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  p->subscriber_ = p->participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!p->publisher_ || !p->subscriber_) throw TransportError("cannot create publisher/subscriber");
  return p;
}

bool Participant::WaitForAcknowledgments(double timeout_s) {
  return publisher_->wait_for_acknowledgments(ToDuration(timeout_s)) == ReturnCode_t::RETCODE_OK;
}

Participant::~Participant() {
  if (!participant_) return;
  // Writers and readers are owned by their unique_ptrs and must be gone by now; delete whatever
  // remains (topics, publisher, subscriber) and the participant.
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::GetTopic(const std::string& topic,
                                  const std::function<dds::TopicDataType*()>& make) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = topics_.find(topic);
  if (it != topics_.end()) return it->second;
  dds::TypeSupport type(make());
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw TransportError("cannot register type " + type_name);
  }
  dds::Topic* t = participant_->create_topic(topic, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw TransportError("cannot create topic '" + topic + "' of type " + type_name);
  topics_[topic] = t;
  return t;
}

}  // namespace roamer::transport
