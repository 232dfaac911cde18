<?xml version="1.0" encoding="UTF-8" ?>
<!-- participant-udp.xml with the WAMS links emulated in the transport path, for realtime
     runs: each process's UDP transport holds every datagram that carries a PMU sample for
     its link's delay, or drops it with the link's loss probability (comm/link_emulation.hpp),
     so the delays are wall-clock time on the wire, as netem would make them. The same
     seeded draws per SG as the lockstep channel (channel.qos). Intra-process delivery is
     off so that an area's own PMUs reach its actuators through the transport as well (an
     actuator's own SG still comes undelayed, as in the model). On a run across
     machines, `wadc launch --host NAME` gives each host's processes a file like this one
     with the host's address whitelisted and every host an initial peer (launch.hosts). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <library_settings><intraprocess_delivery>OFF</intraprocess_delivery></library_settings>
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
    </transport_descriptors>

    <participant profile_name="wadc/participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>wadc_loopback_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy><properties>
          <property><name>wadc.transport.link_emulation</name><value>receive</value></property>
        </properties></propertiesPolicy>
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

  </profiles>
</dds>
