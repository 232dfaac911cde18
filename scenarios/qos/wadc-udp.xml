<?xml version="1.0" encoding="UTF-8" ?>
<!-- scenarios/qos/wadc.xml with UDP loopback only, no shared memory: for runs that kill
     processes (scenarios/launch/agent_fault.yaml). A process SIGKILLed while it holds its
     shared-memory port's lock leaves the senders to that port waiting (runs here froze
     other agents for seconds); over UDP a dead peer costs nothing but lost datagrams.
     Written from wadc.xml by hand: keep the two in step.
     The base QoS of every wadc-dds process: the participant (loopback and shared memory
     only: Fast DDS would otherwise listen on every interface and send discovery multicast
     out of all of them) and the topics of DESIGN.md other than the WAMS links, whose
     profiles live in the wams-*.xml files. Reliable writers beat their heartbeat at 10 ms,
     near the 10 ms control step: the default 3 s turns one lost packet into a stall. Keyed
     topics (one instance per SG, control node or agent) allow 256 instances: the default
     10 would refuse the 19 control nodes of the 68-bus case. The durable topics (policy,
     clock, status) turn data sharing off: with it, an agent restarted during a run missed
     the current policy and clock in runs here. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wadc_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <!-- Multicast does not leave a whitelisted loopback: discovery goes to the unicast
             ports of participant ids 0..63 on 127.0.0.1 (Fast DDS's default range is 4,
             fewer than the 9 processes of a run). -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>wadc_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="wadc/participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>wadc_loopback_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- grid_sim -> PMU publishers: the substation link, no delay. -->
    <data_writer profile_name="wadc/plant/measurement">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>512</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/plant/measurement">
      <qos><reliability><kind>RELIABLE</kind></reliability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>512</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- actuators -> grid_sim: the plant-side link. Its liveliness tells grid_sim that an
         agent died; a deadline of 1 s flags a command stream that stopped. -->
    <data_writer profile_name="wadc/control/command">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>256</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>512</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/control/command">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>256</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>512</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- trainer or grid_sim -> actuators: the current gain rows; late joiners get them. -->
    <data_writer profile_name="wadc/control/policy">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/control/policy">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- grid_sim -> all: the run's phase and the step barrier of lockstep. -->
    <data_writer profile_name="wadc/sim/clock">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>512</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/sim/clock">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>512</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- agents -> grid_sim and the launcher: ready, done, failed. -->
    <data_writer profile_name="wadc/sim/status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/sim/status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
  </profiles>
</dds>
