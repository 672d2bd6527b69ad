<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The `secure` DDS profile (ROAMER_DDS_PROFILE=secure): the same UDPv4-only participant as
  roamer_participant in roamer_profiles.xml (shared memory off, for the reason given there), with
  the DDS-Security builtin plugins:
    - DDS:Auth:PKI-DH: participants authenticate with certificates of the identity CA;
    - DDS:Access:Permissions: the signed governance (discovery and liveliness encrypted, no
      unauthenticated participants, read and write access control on every roamer topic) and each
      identity's signed permissions (what it may publish and subscribe to);
    - DDS:Crypto:AES-GCM-GMAC: sensor and state topics encrypted (AES-GCM authenticates too), the
      health heartbeat signed (GMAC).
  The identity files are not named here: the transport adds them from the environment
  (ROAMER_SECURITY_DIR or ROAMER_SEC_*, README "Security") after checking them, and refuses to start
  without valid ones. Documents are made by tools/security/roamer_provision.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>roamer_udpv4_secure</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="roamer_participant_secure">
      <rtps>
        <userTransports>
          <transport_id>roamer_udpv4_secure</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
