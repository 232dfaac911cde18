<?xml version="1.0" encoding="UTF-8" ?>
<!-- wams-h100ms.xml over best-effort links, for links emulated in the transport
     (participant-emulated-links.xml): a datagram the emulation drops is lost, not repaired, as in the
     paper's loss model, and no heartbeats or acknowledgements ride the links (with them the
     reliable links' traffic doubled and delayed samples were asked for again).
     Written by tools/make_wams_profiles.py; edit freely (a link of its own: copy the
     data_writer below as profile_name="wams/pmu/G5", say, and change it). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="wams/pmu">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
        <latencyBudget><duration><sec>0</sec><nanosec>100000000</nanosec></duration></latencyBudget>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>256</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
      <propertiesPolicy>
        <properties>
          <property><name>wadc.channel.delay</name><value>uniform</value></property>
          <property><name>wadc.channel.loss</name><value>0.0</value></property>
          <property><name>wadc.channel.seed</name><value>1</value></property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_reader profile_name="wams/pmu">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
        <latencyBudget><duration><sec>0</sec><nanosec>100000000</nanosec></duration></latencyBudget>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>256</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
  </profiles>
</dds>
