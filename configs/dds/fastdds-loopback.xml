<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: Apache-2.0
     Fast DDS (eProsima, 2.x) participant profile "torsion" that stays on loopback, the Fast DDS
     counterpart of loopback.xml (docs/topics.md, "Other DDS implementations"):
       - one UDPv4 transport, whitelisted to 127.0.0.1; the builtin transports (UDPv4 on every
         interface and shared memory) are disabled;
       - no multicast: discovery and data use explicit unicast locators on 127.0.0.1, and the
         initial peers are 127.0.0.1 (Fast DDS tries the first 4 participant indices there,
         torsiond's Cyclone participants indices 0..50, so either side finds the other).
     Use: DomainParticipantFactory::load_XML_profiles_file("fastdds-loopback.xml") and
     create_participant_with_profile(domain, "torsion"), or FASTRTPS_DEFAULT_PROFILES_FILE. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>torsion_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="torsion">
      <rtps>
        <userTransports>
          <transport_id>torsion_loopback_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
