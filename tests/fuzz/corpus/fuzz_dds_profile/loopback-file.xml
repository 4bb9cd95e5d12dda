@<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: Apache-2.0
     The loopback profile torsiond and torsion-sub embed (dds::loopback_profile_xml()), as a file:
     for other Cyclone DDS programs on the same machine (e.g. a dashboard, ddsperf) that must stay
     on loopback too. Every participant on lo, no multicast, unicast discovery to 127.0.0.1, and up
     to 51 participants per host (Cyclone's default of 9 allows only 10).
     torsiond does not need this file: "network": "loopback" is the default. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- Key hashes in outgoing data (torsiond adds this to every profile): Fast DDS readers
           then see a participant and its writers leave at once, not at lease expiry. -->
      <GenerateKeyhash>true</GenerateKeyhash>
    </Internal>
  </Domain>
</CycloneDDS>
