#include "roamer/transport/participant_profile.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/stat.h>

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <memory>
#include <sstream>

#include "roamer/transport/dds.h"

namespace roamer::transport {

namespace {
namespace rtps = eprosima::fastrtps::rtps;

constexpr uint16_t kDefaultServerPort = 11811;  // Fast DDS' default discovery server port

bool IsFile(const std::string& p) {
  struct stat st;
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string Env(const EnvLookup& env, const char* name) {
  const char* v = env(name);
  return v ? std::string(v) : std::string();
}

bool IsIpv4(const std::string& s) {
  in_addr a{};
  return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// Variables a profile declares it needs, as the participant property "roamer.requires"
// (comma-separated names): the XML says what the site must supply, the code only checks it.
std::vector<std::string> RequiredVariables(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const std::string* v =
      eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), "roamer.requires");
  std::vector<std::string> out;
  if (!v) return out;
  for (const auto& s : Split(*v, ','))
    if (!Trim(s).empty()) out.push_back(Trim(s));
  return out;
}
}  // namespace

ParticipantProfileSelection ResolveParticipantProfile(const std::string& qos_file, const EnvLookup& env) {
  ParticipantProfileSelection s;
  s.name = Env(env, "ROAMER_DDS_PROFILE");
  if (s.name.empty()) s.name = "simple";
  for (char c : s.name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
      throw TransportError("ROAMER_DDS_PROFILE must be [a-z0-9_]+ (simple, discovery_server, udp_iface, ...), got '" +
                           s.name + "'");
  s.profile = "roamer_participant_" + s.name;
  s.file = Env(env, "ROAMER_DDS_PROFILE_FILE");
  if (s.file.empty()) {
    const auto slash = qos_file.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : qos_file.substr(0, slash);
    s.file = dir + "/participant_" + s.name + ".xml";
    if (!IsFile(s.file)) {
      // A QoS file of its own (a test's or a site's copy) without a participant_simple.xml beside
      // it: `simple` is then that file's own participant profile, as before profiles existed.
      if (s.name == "simple") {
        s.file = qos_file;
        s.profile = "roamer_participant";
        return s;
      }
      throw TransportError("ROAMER_DDS_PROFILE=" + s.name + ": no participant profile file " + s.file);
    }
  } else if (!IsFile(s.file)) {
    throw TransportError("ROAMER_DDS_PROFILE_FILE not found: " + s.file);
  }
  return s;
}

std::vector<DiscoveryServerAddress> ParseDiscoveryServers(const std::string& spec) {
  std::vector<DiscoveryServerAddress> out;
  const auto entries = Split(spec, ';');
  for (size_t i = 0; i < entries.size(); ++i) {
    const std::string e = Trim(entries[i]);
    if (e.empty()) continue;  // position kept: server i is not used
    DiscoveryServerAddress a;
    a.id = static_cast<uint32_t>(i);
    const auto colon = e.find(':');
    a.ipv4 = e.substr(0, colon);
    a.port = kDefaultServerPort;
    if (colon != std::string::npos) {
      const std::string port = e.substr(colon + 1);
      char* end = nullptr;
      const long v = std::strtol(port.c_str(), &end, 10);
      if (port.empty() || *end || v < 1 || v > 65535)
        throw TransportError("ROAMER_DISCOVERY_SERVERS entry " + std::to_string(i) + " '" + e +
                             "': port must be 1..65535");
      a.port = static_cast<uint16_t>(v);
    }
    if (!IsIpv4(a.ipv4))
      throw TransportError("ROAMER_DISCOVERY_SERVERS entry " + std::to_string(i) + " '" + e +
                           "': not an IPv4 address (ip:port)");
    out.push_back(a);
  }
  if (out.empty()) throw TransportError("ROAMER_DISCOVERY_SERVERS lists no server ('ip:port;ip:port')");
  return out;
}

std::string ResolveInterfaceAddress(const std::string& name_or_ip) {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) throw TransportError("getifaddrs failed: cannot list network interfaces");
  std::unique_ptr<ifaddrs, decltype(&::freeifaddrs)> guard(list, &::freeifaddrs);
  std::string names;
  for (ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char buf[INET_ADDRSTRLEN] = {0};
    ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, buf, sizeof buf);
    if (name_or_ip == i->ifa_name || name_or_ip == buf) return buf;
    names += std::string(names.empty() ? "" : ", ") + i->ifa_name + " " + buf;
  }
  throw TransportError("ROAMER_DDS_INTERFACE '" + name_or_ip + "' is no IPv4 interface or address of this host (" +
                       names + ")");
}

std::string ApplySiteSettings(const ParticipantProfileSelection& selection,
                              eprosima::fastdds::dds::DomainParticipantQos* qos, const EnvLookup& env) {
  std::string summary = "participant profile " + selection.profile + " (" + selection.file + ")";
  for (const auto& var : RequiredVariables(*qos))
    if (Env(env, var.c_str()).empty())
      throw TransportError("ROAMER_DDS_PROFILE=" + selection.name + " needs " + var +
                           " (set it in /etc/default/roamer)");

  auto& discovery = qos->wire_protocol().builtin.discovery_config;
  using rtps::DiscoveryProtocol_t;
  if (discovery.discoveryProtocol == DiscoveryProtocol_t::CLIENT ||
      discovery.discoveryProtocol == DiscoveryProtocol_t::SUPER_CLIENT) {
    const std::string spec = Env(env, "ROAMER_DISCOVERY_SERVERS");
    if (spec.empty())
      throw TransportError("ROAMER_DDS_PROFILE=" + selection.name +
                           " is a discovery-server client: set ROAMER_DISCOVERY_SERVERS=\"ip:port;ip:port\"");
    discovery.m_DiscoveryServers.clear();
    summary += ", discovery servers";
    for (const auto& s : ParseDiscoveryServers(spec)) {
      rtps::RemoteServerAttributes server;
      if (!rtps::get_server_client_default_guidPrefix(static_cast<int>(s.id), server.guidPrefix))
        throw TransportError("ROAMER_DISCOVERY_SERVERS: server id " + std::to_string(s.id) + " out of range");
      rtps::Locator_t locator;
      rtps::IPLocator::setIPv4(locator, s.ipv4);
      locator.port = s.port;
      server.metatrafficUnicastLocatorList.push_back(locator);
      discovery.m_DiscoveryServers.push_back(server);
      summary += " " + std::to_string(s.id) + "=" + s.ipv4 + ":" + std::to_string(s.port);
    }
  }

  const std::string iface = Env(env, "ROAMER_DDS_INTERFACE");
  if (!iface.empty()) {
    const std::string address = ResolveInterfaceAddress(iface);
    if (qos->transport().use_builtin_transports)
      throw TransportError("ROAMER_DDS_INTERFACE is set but profile " + selection.profile +
                           " uses the builtin transports (it needs its own UDPv4 transport)");
    int restricted = 0;
    for (auto& t : qos->transport().user_transports) {
      auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t);
      if (!udp) continue;
      // A copy: the descriptor from the XML is shared by every participant of the profile.
      auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
      // Loopback stays allowed: Fast DDS turns a remote locator that is an address of this host
      // (a discovery server on the same computer) into 127.0.0.1, which a whitelist without it
      // would make unreachable. Loopback traffic never leaves the computer.
      copy->interfaceWhiteList = {address};
      if (address != "127.0.0.1") copy->interfaceWhiteList.push_back("127.0.0.1");
      t = copy;
      ++restricted;
    }
    if (restricted == 0)
      throw TransportError("ROAMER_DDS_INTERFACE is set but profile " + selection.profile + " has no UDPv4 transport");
    summary += ", UDPv4 on " + iface + " (" + address + ") and loopback";
  }
  return summary;
}

}  // namespace roamer::transport
