<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the pursuit stack for discovery beyond one host
  (ROS_AUTOMATIC_DISCOVERY_RANGE SUBNET or SYSTEM_DEFAULT, with or without
  ROS_STATIC_PEERS; OFF takes it too, where it changes nothing: no discovery at all). The scripts (scripts/lib/fastdds_profile.sh) point
  FASTRTPS_DEFAULT_PROFILES_FILE here instead of at fastdds.xml whenever the range is not
  LOCALHOST and FASTDDS_BUILTIN_TRANSPORTS is unset; the writer profiles are those of
  fastdds.xml (a 100 ms heartbeat, but for ROS's own bookkeeping topics: why is said
  there), and tests/test_static_fastdds.py checks that they agree.

  The participant profile is Fast DDS's own pair of transports, shared memory and UDPv4,
  with one change: maxInitialPeersRange 32 instead of 4. A peer of ROS_STATIC_PEERS is an
  address without a port, and Fast DDS announces itself there to the discovery ports of
  participant indices 0 to maxInitialPeersRange - 1 only. Where multicast does not reach
  (Wi-Fi, cloud, VPN: the case static peers are for), a host's fifth process and later
  ones were never announced to, so two of them on different hosts never met. Measured
  here (tests/ros/test_multihost.py, six processes on each of two network namespaces,
  multicast between them dropped): with Fast DDS's defaults the fifth and sixth of each
  host heard 10 of the 12 (their own host's six and the other's first four); with this
  profile all heard all 12.

  Not under LOCALHOST: there rmw_fastrtps adds its own shared-memory and UDP transports
  to the ones a profile names (measured with one node: 4 shared-memory segments and 6 UDP
  sockets with this participant profile, 3 and 5 without), so fastdds.xml has none.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pursuit_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>pursuit_udpv4</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="pursuit_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>pursuit_shm</transport_id>
          <transport_id>pursuit_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <data_writer profile_name="pursuit_default_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="ros_discovery_info">
      <times>
        <heartbeatPeriod>
          <sec>3</sec>
          <nanosec>0</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="/parameter_events">
      <times>
        <heartbeatPeriod>
          <sec>3</sec>
          <nanosec>0</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="/rosout">
      <times>
        <heartbeatPeriod>
          <sec>3</sec>
          <nanosec>0</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
