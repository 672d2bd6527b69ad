// GIVEN ROAMER_DDS_PROFILE and the site variables WHEN a service picks its participant profile THEN
// the right XML file and profile are chosen, the site values land in the participant QoS, and a
// missing or wrong value is a clear error naming it. Profiles are loaded and read, no participant
// is created (no DDS traffic).
#include "roamer/transport/participant_profile.h"

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <map>
#include <string>

#include "roamer/transport/dds.h"

using namespace roamer::transport;
namespace fdds = eprosima::fastdds::dds;

namespace {
const std::string kQos = ROAMER_DEPLOY_DIR "/profiles/roamer_profiles.xml";

struct FakeEnv {
  std::map<std::string, std::string> vars;
  EnvLookup lookup() const {
    return [this](const char* name) -> const char* {
      auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  }
};

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const TransportError& e) {
    return e.what();
  }
  return "";
}

fdds::DomainParticipantQos QosOf(const ParticipantProfileSelection& s) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  static std::map<std::string, bool> loaded;
  if (!loaded[s.file]) {
    EXPECT_EQ(factory->load_XML_profiles_file(s.file), ReturnCode_t::RETCODE_OK) << s.file;
    loaded[s.file] = true;
  }
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(factory->get_participant_qos_from_profile(s.profile, qos), ReturnCode_t::RETCODE_OK) << s.profile;
  return qos;
}

std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> Udp(const fdds::DomainParticipantQos& q) {
  for (const auto& t : q.transport().user_transports)
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) return u;
  return nullptr;
}
}  // namespace

TEST(ParticipantProfile, DefaultIsSimpleNextToTheQosFile) {
  FakeEnv env;
  const auto s = ResolveParticipantProfile(kQos, env.lookup());
  EXPECT_EQ(s.name, "simple");
  EXPECT_EQ(s.profile, "roamer_participant_simple");
  EXPECT_EQ(s.file, ROAMER_DEPLOY_DIR "/profiles/participant_simple.xml");
}

TEST(ParticipantProfile, NamedProfileAndExplicitFile) {
  FakeEnv env{{{"ROAMER_DDS_PROFILE", "udp_iface"}}};
  EXPECT_EQ(ResolveParticipantProfile(kQos, env.lookup()).file, ROAMER_DEPLOY_DIR "/profiles/participant_udp_iface.xml");
  env.vars["ROAMER_DDS_PROFILE_FILE"] = ROAMER_DEPLOY_DIR "/profiles/participant_simple.xml";
  const auto s = ResolveParticipantProfile(kQos, env.lookup());
  EXPECT_EQ(s.file, ROAMER_DEPLOY_DIR "/profiles/participant_simple.xml");
  EXPECT_EQ(s.profile, "roamer_participant_udp_iface");
}

TEST(ParticipantProfile, BadNameOrMissingFileIsAClearError) {
  FakeEnv env{{{"ROAMER_DDS_PROFILE", "../etc"}}};
  EXPECT_NE(ErrorOf([&] { ResolveParticipantProfile(kQos, env.lookup()); }).find("[a-z0-9_]+"), std::string::npos);
  env.vars["ROAMER_DDS_PROFILE"] = "no_such_profile";
  EXPECT_NE(ErrorOf([&] { ResolveParticipantProfile(kQos, env.lookup()); }).find("participant_no_such_profile.xml"),
            std::string::npos);
  env.vars["ROAMER_DDS_PROFILE"] = "simple";
  env.vars["ROAMER_DDS_PROFILE_FILE"] = "/nonexistent/p.xml";
  EXPECT_NE(ErrorOf([&] { ResolveParticipantProfile(kQos, env.lookup()); }).find("ROAMER_DDS_PROFILE_FILE"),
            std::string::npos);
}

TEST(ParticipantProfile, DiscoveryServerListPositionsAreServerIds) {
  const auto s = ParseDiscoveryServers("10.77.0.3:11811;10.77.0.4:11812");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].id, 0u);
  EXPECT_EQ(s[0].ipv4, "10.77.0.3");
  EXPECT_EQ(s[0].port, 11811);
  EXPECT_EQ(s[1].id, 1u);
  EXPECT_EQ(s[1].port, 11812);
  const auto skip = ParseDiscoveryServers(";192.168.1.2");  // server 0 not used, 1 on the default port
  ASSERT_EQ(skip.size(), 1u);
  EXPECT_EQ(skip[0].id, 1u);
  EXPECT_EQ(skip[0].port, 11811);
}

TEST(ParticipantProfile, BadDiscoveryServerEntriesNameTheEntry) {
  EXPECT_NE(ErrorOf([] { ParseDiscoveryServers("10.0.0.1:0"); }).find("port"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseDiscoveryServers("10.0.0.1:99999"); }).find("port"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseDiscoveryServers("10.0.0.1:80;server.local:11811"); }).find("entry 1"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseDiscoveryServers(" ; "); }).find("no server"), std::string::npos);
}

TEST(ParticipantProfile, InterfaceByNameOrAddress) {
  EXPECT_EQ(ResolveInterfaceAddress("lo"), "127.0.0.1");
  EXPECT_EQ(ResolveInterfaceAddress("127.0.0.1"), "127.0.0.1");
  EXPECT_NE(ErrorOf([] { ResolveInterfaceAddress("no_such_if0"); }).find("ROAMER_DDS_INTERFACE"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ResolveInterfaceAddress("192.0.2.77"); }).find("no IPv4 interface"), std::string::npos);
}

TEST(ParticipantProfile, SimpleIsUnchangedWithoutSiteValues) {
  FakeEnv env;
  const auto s = ResolveParticipantProfile(kQos, env.lookup());
  auto qos = QosOf(s);
  const auto before = qos;
  ApplySiteSettings(s, &qos, env.lookup());
  EXPECT_TRUE(qos == before);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
            eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
}

TEST(ParticipantProfile, DiscoveryServerClientGetsTheServersOfTheEnvironment) {
  FakeEnv env{{{"ROAMER_DDS_PROFILE", "discovery_server"}}};
  const auto s = ResolveParticipantProfile(kQos, env.lookup());
  auto qos = QosOf(s);
  // Without the servers: an error that names the variable.
  EXPECT_NE(ErrorOf([&] { ApplySiteSettings(s, &qos, env.lookup()); }).find("ROAMER_DISCOVERY_SERVERS"),
            std::string::npos);
  env.vars["ROAMER_DISCOVERY_SERVERS"] = "10.77.0.3:11811;10.77.0.3:11812";
  const std::string summary = ApplySiteSettings(s, &qos, env.lookup());
  const auto& d = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(d.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(d.m_DiscoveryServers.size(), 2u);
  // The servers' GUID prefixes are those `fastdds discovery -i 0` and `-i 1` use.
  eprosima::fastrtps::rtps::GuidPrefix_t p1;
  ASSERT_TRUE(eprosima::fastrtps::rtps::get_server_client_default_guidPrefix(1, p1));
  auto it = d.m_DiscoveryServers.begin();
  ++it;
  EXPECT_EQ(it->guidPrefix, p1);
  EXPECT_EQ(it->metatrafficUnicastLocatorList.begin()->port, 11812u);
  EXPECT_NE(summary.find("1=10.77.0.3:11812"), std::string::npos);
  ASSERT_TRUE(Udp(qos));
  EXPECT_EQ(Udp(qos)->maxMessageSize, 1472u);
}

TEST(ParticipantProfile, UdpIfaceNeedsAndWhitelistsTheInterface) {
  FakeEnv env{{{"ROAMER_DDS_PROFILE", "udp_iface"}}};
  const auto s = ResolveParticipantProfile(kQos, env.lookup());
  auto qos = QosOf(s);
  EXPECT_NE(ErrorOf([&] { ApplySiteSettings(s, &qos, env.lookup()); }).find("needs ROAMER_DDS_INTERFACE"),
            std::string::npos);
  env.vars["ROAMER_DDS_INTERFACE"] = "lo";
  const auto shared = Udp(qos);
  ApplySiteSettings(s, &qos, env.lookup());
  ASSERT_TRUE(Udp(qos));
  EXPECT_EQ(Udp(qos)->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});  // loopback once
  EXPECT_TRUE(shared->interfaceWhiteList.empty()) << "the profile's own descriptor must stay untouched";
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
            eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
}
