<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile for graphs of more than 32 processes on one host (run_pursuit.sh
  switches to it by itself, with ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT, when the
  discovery range is LOCALHOST and the run has more participants than that).

  Why: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, rmw_fastrtps (Jazzy) announces each
  participant to the discovery ports of participant indices 0 to 31 on 127.0.0.1 only
  (its UDP transport's maxInitialPeersRange = 32), and no XML can change that: the rmw
  sets those transports itself. Two participants that both got an index past 31 never
  discover each other. Measured here: 60 robot processes, the world started last; the
  30-odd robots past index 31 never received a world state, every tick waited out the
  coordinator's 2 s timeout, the run fell to 0.3 ticks/s and left the headless trajectory.

  This profile is what LOCALHOST sets, with the range raised to 120 (the most the RTPS
  port formula allows in one domain): shared memory for data, UDP on 127.0.0.1 only,
  unicast discovery to 127.0.0.1, no multicast. Discovery still never leaves the host.
  The writer profiles are those of fastdds.xml (tests/test_static_fastdds.py checks it).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pursuit_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>pursuit_udp_localhost</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>120</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="pursuit_localhost_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>pursuit_shm</transport_id>
          <transport_id>pursuit_udp_localhost</transport_id>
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
