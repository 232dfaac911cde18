<?xml version="1.0" encoding="UTF-8" ?>
<!-- The QoS of the topics of docs/architecture.md other than the WAMS links (whose profiles live in
     the wams-*.xml files), one data_writer and one data_reader profile per topic, named as
     the topic. Every process loads this file with one participant file (participant-*.xml).
     Reliable writers beat their heartbeat at 10 ms, near the 10 ms control step: the
     default 3 s turns one lost packet into a stall. Keyed topics (one instance per SG,
     control node or agent) allow 256 instances: the default 10 would refuse the 19 control
     nodes of the 68-bus case. Data sharing is off on every topic (and link): with it, an
     agent restarted during a run missed the current policy and clock; off, lockstep costs
     the same (bench/launch_bench.py). Topics whose late joiners need nothing old are
     VOLATILE on both ends, the writer too (Fast DDS's writers default to TRANSIENT_LOCAL).
     A writer whose readers changed clears its acknowledged history (comm/participant.hpp,
     HistoryRelease, says why and which writers). Histories start with room for 16 samples
     (allocated_samples) and grow up to their depth: with 512 allocated up front, malloc and
     the page faults of those pools were most of a process's start-up CPU. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- grid_sim -> PMU publishers: the substation link, no delay. -->
    <data_writer profile_name="wadc/plant/measurement">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/plant/measurement">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- actuators -> grid_sim: the plant-side link. Its liveliness tells grid_sim that an
         agent died; a deadline of 1 s flags a command stream that stopped. -->
    <data_writer profile_name="wadc/control/command">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>256</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/control/command">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>256</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- trainer or grid_sim -> actuators: the current gain rows; late joiners get them. -->
    <data_writer profile_name="wadc/control/policy">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/control/policy">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- grid_sim -> all: the run's phase and the step barrier of lockstep. -->
    <data_writer profile_name="wadc/sim/clock">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/sim/clock">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>2048</max_samples><max_instances>256</max_instances><max_samples_per_instance>8</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- agents -> grid_sim and the launcher: ready, done, failed. -->
    <data_writer profile_name="wadc/sim/status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/sim/status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
    </data_reader>

    <!-- each agent -> grid_sim: its end-of-run report, once; durable for a grid_sim that
         matches late. A topic per agent (wadc/sim/report/<agent>) with this profile. -->
    <data_writer profile_name="wadc/sim/report">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/sim/report">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- trainer -> rollout workers: the statistics of xi', durable for late workers. -->
    <data_writer profile_name="wadc/train/setup">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/train/setup">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- trainer <-> rollout workers: the M evaluations of an iteration and their results,
         none lost (a lost one would stall the iteration until its timeout). -->
    <data_writer profile_name="wadc/train/request">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/train/request">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos></topic>
    </data_reader>
    <data_writer profile_name="wadc/train/result">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/train/result">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos></topic>
    </data_reader>
    <!-- a sweep -> scenario workers: the case files its runs name, once each, durable for
         late workers (one sample per case: its key; room for far more cases than a
         sweep names, Fast DDS's default being 10). -->
    <data_writer profile_name="wadc/experiment/case">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/experiment/case">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
    <!-- a sweep <-> scenario workers: one run of a design on a test scenario and its
         measures, none lost. The sweep keeps a few requests per worker under way, so the
         history holds far fewer than its depth; volatile: a worker that joins gets only
         what is addressed to it from then on. -->
    <data_writer profile_name="wadc/experiment/run_request">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/experiment/run_request">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    </data_reader>
    <data_writer profile_name="wadc/experiment/run_result">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wadc/experiment/run_result">
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
