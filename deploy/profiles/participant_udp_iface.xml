<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Participant profile "udp_iface" (ROAMER_DDS_PROFILE=udp_iface): several computers on one
  network, simple discovery, UDPv4 only on the interface named by ROAMER_DDS_INTERFACE (name, e.g.
  enp3s0, or one of its IPv4 addresses; the transport resolves it and whitelists the address), no
  shared memory (it cannot cross hosts, and a killed process holding a segment's mutex takes its
  peers' readers down).
  Sizes for the 400 Hz streams: a State sample is 536 B of payload (67 doubles) plus header and
  RTPS overhead, well under 1 kB, an IMU sample about 100 B. maxMessageSize 1472 B (a 1500 B
  Ethernet MTU less the IP and UDP headers) keeps each of them in one unfragmented datagram, so one
  lost frame never loses a neighbouring sample; larger samples are fragmented by RTPS, which
  repairs a lost fragment, not the kernel, which drops the whole datagram. The two streams are
  about 800 samples/s and 0.3 MB/s: a 2 MiB receive buffer holds several seconds of them while a
  reader thread is descheduled, 1 MiB of send buffer absorbs retransmission bursts. The kernel
  caps both at net.core.rmem_max / wmem_max: raise those (README "Across computers").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>roamer_udpv4_iface</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>1472</maxMessageSize>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="roamer_participant_udp_iface">
      <rtps>
        <userTransports>
          <transport_id>roamer_udpv4_iface</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property><name>roamer.requires</name><value>ROAMER_DDS_INTERFACE</value></property>
          </properties>
        </propertiesPolicy>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
