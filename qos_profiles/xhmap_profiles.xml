<?xml version="1.0" encoding="UTF-8" ?>
<!--
  xhmap QoS and transport profiles for Fast DDS 2.9.

  Topic profiles (data_writer / data_reader of the same name) equal the ROS 2
  profiles of the same name:
    sensor_data  BEST_EFFORT  VOLATILE         KEEP_LAST 5
    default      RELIABLE     VOLATILE         KEEP_LAST 10
    map          RELIABLE     TRANSIENT_LOCAL  KEEP_LAST 1
  History memory is PREALLOCATED_WITH_REALLOC everywhere: plain PREALLOCATED
  caps samples of unbounded sequences (images, grids) at the size of the first.
  Writers publish SYNCHRONOUSLY: write() sends on the caller's thread (the
  asynchronous mode's extra thread hop measured 1.72 against 1.52 ms for a
  1.2 MB disparity map, benchmarks/services/run_transport_probe.sh).
  Data sharing is left AUTOMATIC (Fast DDS's default): it engages between
  endpoints of one host whose type is bounded, which the services declare for
  rt/stereo/disparity (CheckedType's shared_bound); everyone else is served by
  the transports below.

  Participant (transport) profiles:
    default           shared memory + UDPv4 on all interfaces (Fast DDS defaults)
    localhost         shared memory + UDPv4 bound to 127.0.0.1, unicast discovery
                      to participant ids 0..31 on 127.0.0.1 only, no multicast:
                      nothing leaves the machine; announcements every 250 ms, so
                      restarts are found at once
    udp               UDPv4 only (e.g. between containers without a shared /dev/shm)
    discovery_client  discovery server client of a server on 127.0.0.1:11811
                      (start one with: fastdds discovery -i 0 -l 127.0.0.1 -p 11811)

  Shared memory segments hold several 640x480 32FC1 disparity maps (1.2 MB).
  Over the transports such a map still travels as ~20 fragments of 64 KB,
  shared memory included: Fast DDS 2.9 fragments to the smallest maximum
  message size among a participant's transports, UDP's. Data sharing avoids
  the transports altogether.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>xhmap_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
        <!-- A dead reader's port is declared broken by the peers' 1 s
             watchdog once its reader has not moved for this long (default
             1000 ms: 1 to 2 s after the death, rather than at most 1 s). -->
        <healthy_check_timeout_ms>250</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>xhmap_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- A 640x480 float disparity map is 1.2 MB: a vendor without shared
             memory sends it as about 20 datagrams of 64 KB in one burst, which
             overflows Linux's default 208 KB socket buffer (RcvbufErrors in
             /proc/net/snmp) and loses the best-effort sample. 4 MiB holds
             three such maps. Linux caps the request at net.core.rmem_max. -->
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- An initial peer without a port stands for the well-known ports
             of participant ids 0..N-1 at its address. Fast DDS' N is 4, so
             a fifth process on the host (ids count up from 0) and the
             fourth would never meet; 32, as rmw_fastrtps' LOCALHOST range
             uses, at the cost of 32 datagrams per announcement. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>xhmap_udp</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="default">
      <rtps>
        <userTransports>
          <transport_id>xhmap_shm</transport_id>
          <transport_id>xhmap_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="localhost">
      <rtps>
        <userTransports>
          <transport_id>xhmap_shm</transport_id>
          <transport_id>xhmap_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <!-- No defaultUnicastLocatorList: one would pin user data to UDP and
             keep large samples off shared memory. The UDP transport is
             whitelisted to 127.0.0.1, so its default locators are loopback. -->
        <builtin>
          <!-- Participant announcements every 250 ms instead of Fast DDS's
               3 s (lease 20 s as before). Fast DDS 2.9 sends a new
               participant's first announcement before it starts receiving
               (RTPSParticipantImpl::enable), so the peers' immediate replies
               are dropped and it learns of them only from their next periodic
               announcement: a restarted service waited up to 3 s for its
               peers. The cost is a few hundred small datagrams a second on
               the loopback. -->
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <!-- A unicast metatraffic locator replaces the default multicast one,
               so no multicast socket is opened; port 0 means the well-known
               port of this participant id. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <!-- Discovery goes to the well-known unicast ports of participant
               ids 0..31 (maxInitialPeersRange) on 127.0.0.1. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="udp">
      <rtps>
        <userTransports>
          <transport_id>xhmap_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="discovery_client">
      <rtps>
        <userTransports>
          <transport_id>xhmap_shm</transport_id>
          <transport_id>xhmap_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="sensor_data">
      <qos>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="sensor_data">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="default">
      <qos>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="default">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="map">
      <qos>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="map">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- The ROS 2 graph (ros_discovery_info, rmw_dds_common
         ParticipantEntitiesInfo): the QoS rmw gives it, so ROS 2 nodes of
         any vendor receive the last announcement when they join. -->
    <data_writer profile_name="ros_discovery_info">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
  </profiles>
</dds>
