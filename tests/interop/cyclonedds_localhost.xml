<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS 0.10: keep every packet on this machine.

  Only the loopback interface is used, multicast is off, and participants find
  each other by unicast SPDP sent to 127.0.0.1. Select it with
  CYCLONEDDS_URI=file:///path/to/cyclonedds_localhost.xml.

  Port arithmetic (RTPS 2.x well-known ports, PB 7400, DG 250, PG 2):
    SPDP (discovery) unicast port = 7400 + 250 * domain + 10 + 2 * participant_index
    user data unicast port        = 7400 + 250 * domain + 11 + 2 * participant_index
  e.g. domain 17, index 0: discovery on 11660, data on 11661; index 1: 11662/11663.
  The multicast ports (7400 + 250 * domain and + 1) are never opened here.

  ParticipantIndex auto makes each process bind the lowest index whose
  discovery port is free, so the first processes on a domain get indices
  0, 1, 2, ... A Peer without a port makes Cyclone send SPDP to the
  discovery ports of the first MaxAutoParticipantIndex indices on 127.0.0.1
  (0..8 with the value 9 below). Fast DDS with the unicast initial peer
  127.0.0.1 (no port) probes only the lowest few ids starting at 0, and both
  vendors draw their ids from the same port space, so a Cyclone process
  lands in 0..4 as long as fewer than five participants share the domain on
  this machine. Above that range discovery still works one way round: the
  Cyclone side announces itself to the Fast DDS ports, and Fast DDS learns
  the Cyclone locators from that announcement.

  Cyclone 0.10 binds its receive sockets to the wildcard address
  (0.0.0.0:port, visible in ss -uanp) and has no setting to narrow that; it
  advertises and sends to 127.0.0.1 only, so no packet leaves the machine.
  Shared memory (iceoryx) is off by Cyclone's default, so the path under
  test is UDP.
-->
<CycloneDDS>
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
