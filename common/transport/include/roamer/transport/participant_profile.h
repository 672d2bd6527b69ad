#pragma once
// Which participant profile every service uses, and the per-site values the XML cannot hold.
//
//   ROAMER_DDS_PROFILE=<name>        simple (default), discovery_server, udp_iface, ...
//   ROAMER_DDS_PROFILE_FILE=<path>   the participant XML; default participant_<name>.xml in the
//                                    directory of the QoS file (ROAMER_PROFILES)
//   ROAMER_DISCOVERY_SERVERS="ip:port;ip:port"   servers of a CLIENT profile; the position is the
//                                    server id (`fastdds discovery -i <id>`), as in Fast DDS'
//                                    ROS_DISCOVERY_SERVER; an empty position skips that id
//   ROAMER_DDS_INTERFACE=<name|IPv4> restricts every UDPv4 transport of the profile to that
//                                    interface (required by udp_iface, optional for the others)
//
// The participant file is loaded after the QoS file and must define the profile
// roamer_participant_<name>. What is applied in code is decided by the profile's content, not its
// name: a CLIENT discovery protocol takes ROAMER_DISCOVERY_SERVERS, UDPv4 user transports take
// ROAMER_DDS_INTERFACE, so another profile on the same contract needs no code.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace roamer::transport {

/// Environment lookup (std::getenv in services; a map in tests). Returns nullptr when unset.
using EnvLookup = std::function<const char*(const char*)>;
inline const char* ProcessEnv(const char* name) { return std::getenv(name); }

struct ParticipantProfileSelection {
  std::string name;     ///< ROAMER_DDS_PROFILE, e.g. "simple"
  std::string file;     ///< the participant XML to load after the QoS file
  std::string profile;  ///< "roamer_participant_" + name
};

/// The selection for `qos_file` (the resolved ROAMER_PROFILES). Throws TransportError if the name is
/// not [a-z0-9_]+ or the participant file does not exist.
ParticipantProfileSelection ResolveParticipantProfile(const std::string& qos_file,
                                                      const EnvLookup& env = ProcessEnv);

struct DiscoveryServerAddress {
  uint32_t id = 0;    ///< server id: position in the list, the `-i` of `fastdds discovery`
  std::string ipv4;   ///< dotted quad
  uint16_t port = 0;  ///< UDP port (11811 when the entry gives none, as Fast DDS does)
};

/// Parses "ip[:port];ip[:port]" (ROAMER_DISCOVERY_SERVERS). Throws TransportError naming the bad
/// entry; an all-empty list is an error.
std::vector<DiscoveryServerAddress> ParseDiscoveryServers(const std::string& spec);

/// The IPv4 address of `name_or_ip`: an interface name (first IPv4 address of that interface) or a
/// dotted quad, returned as is when it is an address of this host. Throws TransportError otherwise.
std::string ResolveInterfaceAddress(const std::string& name_or_ip);

/// Applies the site values to a participant QoS read from `selection.profile`: discovery servers
/// for a CLIENT profile, the interface whitelist for its UDPv4 transports. Throws TransportError
/// when a value the profile needs is missing or wrong. Returns a one-line summary for the log.
std::string ApplySiteSettings(const ParticipantProfileSelection& selection,
                              eprosima::fastdds::dds::DomainParticipantQos* qos,
                              const EnvLookup& env = ProcessEnv);

}  // namespace roamer::transport
