#!/usr/bin/env python3
"""Writes the WAMS link profiles of the paper's settings into scenarios/qos/.

Each file holds the data_writer profile "wams/pmu" (every SG's PMU link) and the matching
data_reader profile. The delay bound is the standard latency_budget; the channel model is
in properties (see comm/wams_profiles.hpp). A user changes one link by adding a profile
"wams/pmu/<generator id>" to a copy of a file: no code changes.
"""
import pathlib
import sys

# The QoS both ends of a link share (a reader asks for what the writer offers). Deadline: a
# PMU silent for 1 s of wall clock is reported on both ends (the agents' reports count it).
# Data sharing off and volatile writers, as on the topics (scenarios/qos/topics.xml says why).
SHARED_QOS = """      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>{reliability}</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period></liveliness>
        <latencyBudget><duration><sec>0</sec><nanosec>{budget_ns}</nanosec></duration></latencyBudget>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>256</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>"""

TEMPLATE = """<?xml version="1.0" encoding="UTF-8" ?>
<!-- {title}
     Written by tools/make_wams_profiles.py; edit freely (a link of its own: copy the
     data_writer below as profile_name="wams/pmu/G5", say, and change it). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="wams/pmu">
{shared_qos}
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
      <propertiesPolicy>
        <properties>
          <property><name>wadc.channel.delay</name><value>{delay}</value></property>
          <property><name>wadc.channel.loss</name><value>{loss}</value></property>
          <property><name>wadc.channel.seed</name><value>1</value></property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_reader profile_name="wams/pmu">
{shared_qos}
    </data_reader>
  </profiles>
</dds>
"""

# (file stem, title, h_max in s, delay kind, loss probability, reliability). Reliable links
# for lockstep, where delay and loss are applied at the receiver in simulation time and no
# sample may go missing; best effort for links emulated in the transport.
SETTINGS = [
    ("wams-ideal", "An ideal WAMS: no delay, no loss.", 0.0, "fixed", 0.0, "RELIABLE"),
    ("wams-h20ms", "Delays h_i ~ U[0, 0.02 s] per SG link (paper V-B), no loss.", 0.02, "uniform", 0.0, "RELIABLE"),
    ("wams-h60ms", "Delays h_i ~ U[0, 0.06 s] per SG link (paper V-B), no loss.", 0.06, "uniform", 0.0, "RELIABLE"),
    ("wams-h100ms", "Delays h_i ~ U[0, 0.10 s] per SG link (paper V-B), no loss.", 0.10, "uniform", 0.0, "RELIABLE"),
] + [
    (f"wams-h100ms-loss{p:g}", f"Delays U[0, 0.10 s] and i.i.d. packet loss p = {p:g} % with "
     "hold-last (paper V-D).", 0.10, "uniform", p / 100.0, "RELIABLE")
    for p in (2.5, 5, 7.5, 10)
] + [
    ("wams-h100ms-best-effort", "wams-h100ms.xml over best-effort links, for links emulated in "
     "the transport\n     (participant-emulated-links.xml): a datagram the emulation drops is lost, "
     "not repaired, as in the\n     paper's loss model, and no heartbeats or acknowledgements ride "
     "the links (with them the\n     reliable links' traffic doubled and delayed samples were asked "
     "for again).", 0.10, "uniform", 0.0, "BEST_EFFORT"),
]


def main() -> None:
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "scenarios/qos")
    for stem, title, h_max, delay, loss, reliability in SETTINGS:
        shared_qos = SHARED_QOS.format(budget_ns=round(h_max * 1e9), reliability=reliability)
        text = TEMPLATE.format(title=title, shared_qos=shared_qos, delay=delay, loss=loss)
        (out / f"{stem}.xml").write_text(text)


if __name__ == "__main__":
    main()
