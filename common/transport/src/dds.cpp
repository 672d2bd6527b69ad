#include "roamer/transport/dds.h"

#include "roamer/transport/participant_profile.h"

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <set>

#include "roamer/transport/security.h"

namespace roamer::transport {

namespace dds = eprosima::fastdds::dds;

namespace {
bool FileExists(const std::string& p) {
  struct stat st;
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Fast DDS reports duplicate profiles when a file is loaded twice; each file is loaded once per process.
void LoadProfilesOnce(const std::string& file) {
  static std::mutex mu;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mu);
  if (loaded.count(file)) return;
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
    throw TransportError("cannot load Fast DDS profiles from " + file);
  loaded.insert(file);
}

bool HasProperty(const dds::DomainParticipantQos& qos, const std::string& name) {
  for (const auto& p : qos.properties().properties())
    if (p.name() == name) return true;
  return false;
}

void SetProperty(dds::DomainParticipantQos& qos, const std::string& name, const std::string& value) {
  for (auto& p : qos.properties().properties()) {
    if (p.name() == name) {
      p.value() = value;
      return;
    }
  }
  qos.properties().properties().emplace_back(name, value);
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
  // The participant profile: named by the caller, else chosen by ROAMER_DDS_PROFILE from its own
  // file (participant_profile.h), which is loaded after the QoS file.
  std::optional<ParticipantProfileSelection> selection;
  std::string profile = options.participant_profile;
  if (profile.empty()) {
    selection = ResolveParticipantProfile(p->profiles_file_);
    profile = selection->profile;
  }
  LoadProfilesOnce(p->profiles_file_);
  if (selection) LoadProfilesOnce(selection->file);
  dds::DomainParticipantQos qos;
  const std::string& profile_file = selection ? selection->file : p->profiles_file_;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw TransportError("participant profile '" + profile + "' not in " + profile_file);
  if (selection) p->participant_summary_ = ApplySiteSettings(*selection, &qos);
  auto& protocol = qos.wire_protocol().builtin.discovery_config.discoveryProtocol;
  if (options.discover_all_endpoints && protocol == eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT)
    protocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT;
  qos.name(options.name);
  // A profile that names the authentication plugin is a secure one: it runs with the identity
  // files from the environment, checked here, or not at all. Identity files given to a profile
  // without security plugins are refused too: the operator meant to run protected.
  const bool secure = HasProperty(qos, "dds.sec.auth.plugin");
  p->secure_ = secure;
  if (secure) {
    const SecurityFiles f = ResolveSecurityFiles(options.identity.empty() ? options.name : options.identity);
    CheckSecurityFiles(f);
    const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
    const std::string access = "dds.sec.access.builtin.Access-Permissions.";
    SetProperty(qos, auth + "identity_ca", "file://" + f.identity_ca);
    SetProperty(qos, auth + "identity_certificate", "file://" + f.certificate);
    SetProperty(qos, auth + "private_key", "file://" + f.private_key);
    if (!f.identity_crl.empty()) SetProperty(qos, auth + "identity_crl", "file://" + f.identity_crl);
    SetProperty(qos, access + "permissions_ca", "file://" + f.permissions_ca);
    SetProperty(qos, access + "governance", "file://" + f.governance);
    SetProperty(qos, access + "permissions", "file://" + f.permissions);
    p->identity_ = f.identity;
  } else if (SecurityEnvironmentSet()) {
    throw TransportError("security identity files are set (ROAMER_SECURITY_DIR / ROAMER_SEC_*) but participant profile '" +
                         profile + "' has no security plugins: set ROAMER_DDS_PROFILE=secure");
  }
  p->participant_ = factory->create_participant(p->domain_id_, qos);
  if (!p->participant_) {
    if (secure)
      throw TransportError("the security plugins refused identity '" + p->identity_ + "' on domain " +
                           std::to_string(p->domain_id_) +
                           " (permissions grant not matching the certificate, or outside its validity; see the "
                           "Fast DDS error above)");
    throw TransportError("cannot create participant on domain " + std::to_string(p->domain_id_));
  }
  p->publisher_ = p->participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  p->subscriber_ = p->participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!p->publisher_ || !p->subscriber_) throw TransportError("cannot create publisher/subscriber");
  return p;
}

bool Participant::WaitForAcknowledgments(double timeout_s) {
  // Publisher::wait_for_acknowledgments gives each writer the whole timeout in turn; one deadline
  // for all of them keeps the bound the caller asked for.
  std::vector<dds::DataWriter*> writers;
  publisher_->get_datawriters(writers);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool all = true;
  for (dds::DataWriter* w : writers) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (w->wait_for_acknowledgments(ToDuration(std::max(0.0, left))) != ReturnCode_t::RETCODE_OK) all = false;
  }
  return all;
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
