<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Participant profile "discovery_server" (ROAMER_DDS_PROFILE=discovery_server): every service is
  a CLIENT of the discovery servers (`fastdds discovery`, units roamer-discovery.service and
  roamer-discovery-backup.service) instead of multicasting to every participant. Across computers
  this needs no multicast between hosts, and discovery traffic grows with the number of
  participants, not its square.
  The servers' addresses are per site: the transport fills them in from
  ROAMER_DISCOVERY_SERVERS="ip:port;ip:port" (position = server id, `fastdds discovery -i <id>`).
  Every client lists both servers and each server knows every client, so when one server dies the
  other keeps relaying discovery (participant announcements and new endpoints); endpoints already
  matched talk directly and are not affected by either server.
  Transport: as udp_iface (UDPv4 only, sizes for the 400 Hz streams); ROAMER_DDS_INTERFACE, if
  set, restricts it to one interface.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>roamer_udpv4_discovery_server</transport_id>
        <type>UDPv4</type>
        <!-- See participant_udp_iface.xml for these figures. -->
        <maxMessageSize>1472</maxMessageSize>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="roamer_participant_discovery_server">
      <rtps>
        <userTransports>
          <transport_id>roamer_udpv4_discovery_server</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <!-- What the site must supply (checked at start-up, with a clear error). -->
            <property><name>roamer.requires</name><value>ROAMER_DISCOVERY_SERVERS</value></property>
          </properties>
        </propertiesPolicy>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <!-- A client pings servers it is not connected to at this period: after a link or a
                 server comes back, discovery resumes within it (Fast DDS' default is 450 ms). -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
