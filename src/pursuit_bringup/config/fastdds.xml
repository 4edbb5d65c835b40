<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the pursuit stack (env.sh and the docker image point
  FASTRTPS_DEFAULT_PROFILES_FILE / FASTDDS_DEFAULT_PROFILES_FILE here).

  Why: the protocol's topics are reliable + transient_local. A sample written before a
  writer has matched a reader (DDS discovery is not symmetric in time) reaches that
  reader only through the writer's history, after the next heartbeat; Fast DDS's default
  heartbeat period is 3 s, longer than the protocol's 2 s timeouts, so the first tick of
  a freshly started graph could time out. A 100 ms heartbeat makes that recovery prompt.
  The ROS QoS of every endpoint still comes from the nodes; only writer timing is set here.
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
  </profiles>
</dds>
