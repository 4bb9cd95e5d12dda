@<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: Apache-2.0
     Example Cyclone DDS profile for a test rig: torsiond publishes on the rig network so that
     dashboards on other machines see it. Name it in the daemon config:
       "dds": { "network": "/etc/torsion/dds-rig.xml", "domain_id": 0, "partition": "rig-3" }
     and give the dashboards (and the network option of torsion-sub) the same profile.
     Replace the interface name and the peers with the rig's; the partition keeps several rigs
     on one network apart. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <!-- The rig network interface (see `ip -br link`). -->
        <NetworkInterface name="enp3s0"/>
      </Interfaces>
      <!-- Multicast discovery on the rig LAN; set false and list Peers where multicast is blocked. -->
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <!-- <Peer address="192.168.10.20"/>  the dashboard PC, when multicast is not allowed -->
      </Peers>
    </Discovery>
    <Internal>
      <!-- Key hashes in outgoing data (torsiond adds this to every profile): Fast DDS readers
           then see a participant and its writers leave at once, not at lease expiry. -->
      <GenerateKeyhash>true</GenerateKeyhash>
    </Internal>
  </Domain>
</CycloneDDS>
