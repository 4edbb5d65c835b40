<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the pursuit stack under ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
  (the scripts' default): env.sh and the scripts point FASTRTPS_DEFAULT_PROFILES_FILE and
  FASTDDS_DEFAULT_PROFILES_FILE here, and at fastdds_subnet.xml under any other range
  (scripts/lib/fastdds_profile.sh); the docker image uses docker/fastdds_udp.xml, UDP
  only with the same heartbeats.

  Why: the protocol's topics are reliable + transient_local. A sample written before a
  writer has matched a reader (DDS discovery is not symmetric in time) reaches that
  reader only through the writer's history, after the next heartbeat; Fast DDS's default
  heartbeat period is 3 s, longer than the protocol's 2 s timeouts, so the first tick of
  a freshly started graph could time out. A 100 ms heartbeat makes that recovery prompt.
  The ROS QoS of every endpoint still comes from the nodes; only writer timing is set here.

  Except for ROS's own bookkeeping topics: every participant writes ros_discovery_info
  and every other one reads it, so its writers and readers grow as the square of the
  processes on a host, and a 100 ms heartbeat on each of those pairs is what made 60 robot
  processes collapse. Measured here (python bench/bench_idle_graph.py: 60 idle robot
  processes and a coordinator, no ticks, discovery as run_pursuit.sh sets it, CPU of all
  their threads over 20 s after 120 s): 1.98 of the 2 cores with the 100 ms heartbeat on
  every writer, 0.73 with the profiles below, 0.67 with Fast DDS's defaults everywhere.
  rmw_fastrtps applies a
  data_writer profile named like a topic to that topic's writers (ros_discovery_info,
  /parameter_events and /rosout below keep Fast DDS's 3 s default).

  No participant profile here: under ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (the
  scripts' default) rmw_fastrtps adds its own shared-memory and UDP transports to any the
  profile names, so one here would open a second set. Under any other range the scripts
  take fastdds_subnet.xml instead: these writer profiles and a participant that reaches
  32 processes a host through ROS_STATIC_PEERS.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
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
