<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the pursuit containers (docker/Dockerfile copies it to
  /etc/pursuit/fastdds_udp.xml and points FASTDDS_DEFAULT_PROFILES_FILE and
  FASTRTPS_DEFAULT_PROFILES_FILE at it).

  Why UDP only: by default Fast DDS also creates a shared-memory transport and prefers it
  between participants it believes share a host. Containers with network_mode host look
  like one host to each other, but without a shared /dev/shm the segments of one
  container are not those of another: discovery (over UDP) succeeds, the topics show up,
  and no sample is delivered. With the builtin transports off and one UDPv4 transport,
  every sample goes over UDP, within a host and across hosts alike.
  maxInitialPeersRange 32 (Fast DDS's default is 4): ROS_STATIC_PEERS names hosts, not
  ports, and Fast DDS announces itself only to the first maxInitialPeersRange
  participants of each; without multicast a host's fifth container was never found
  (src/pursuit_bringup/config/fastdds_subnet.xml says what was measured).

  The writer profiles are those of src/pursuit_bringup/config/fastdds.xml (a 100 ms
  heartbeat, but for ROS's own bookkeeping topics: why is said there);
  tests/test_static_fastdds.py checks that both agree.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pursuit_udpv4</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="pursuit_udp_participant" is_default_profile="true">
      <rtps>
        <userTransports>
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
