<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Participant profile "simple" (ROAMER_DDS_PROFILE=simple, the default): one computer, simple
  discovery (SPDP multicast), UDPv4 only. Loaded after roamer_profiles.xml (the QoS).
  Shared memory stays off on purpose: when a process is SIGKILLed while it holds a segment's
  interprocess mutex, the other processes' readers throw ("owner died without unlocking") and
  terminate; killing a service must never take its peers down.
  ROAMER_DDS_INTERFACE, if set, restricts the UDPv4 transport to that interface.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>roamer_udpv4_simple</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="roamer_participant_simple">
      <rtps>
        <userTransports>
          <transport_id>roamer_udpv4_simple</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A killed process disappears from discovery after 3 s; the liveliness QoS of the
                 writers detects a dead writer much sooner. -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
