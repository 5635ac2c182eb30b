<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS profile for Vantage: loopback only, no multicast. The default CYCLONEDDS_URI of
  `make run` and of the tests (file://<repo>/config/dds/loopback.xml), so nothing leaves the host
  and no network is needed. Discovery goes by unicast to 127.0.0.1; participant indices are
  assigned automatically, up to MaxAutoParticipantIndex + 1 participants per domain on the host.
  To watch a robot from another machine, point CYCLONEDDS_URI at a profile with a real interface.
-->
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
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
