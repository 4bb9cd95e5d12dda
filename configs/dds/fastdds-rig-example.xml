<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: Apache-2.0
     Example Fast DDS (eProsima, 2.x) participant profile "torsion" for a dashboard on the rig
     network, beside rig-example.xml (Cyclone). Discovery as Cyclone's "AllowMulticast spdp":
     participants announce themselves on the standard multicast group 239.255.0.1 (Fast DDS's
     default metatraffic multicast), data goes unicast.
     Replace the address with this machine's rig-network address (Fast DDS 2.9 whitelists
     addresses, not interface names). Where multicast is blocked, list torsiond's host under
     initialPeersList (torsiond's profile must then list this host under Peers too).
     The partition (config dds.partition) and domain must be the daemon's. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>torsion_rig_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <!-- this machine's address on the rig network (see `ip -br addr`) -->
          <address>192.168.10.20</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="torsion">
      <rtps>
        <userTransports>
          <transport_id>torsion_rig_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <!-- Without multicast:
          <initialPeersList>
            <locator><udpv4><address>192.168.10.10</address></udpv4></locator>
          </initialPeersList>
          -->
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
