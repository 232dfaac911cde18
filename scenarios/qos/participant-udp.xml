<?xml version="1.0" encoding="UTF-8" ?>
<!-- participant-loopback.xml without shared memory: UDP on loopback only, for runs that
     kill processes (scenarios/launch/agent_fault.yaml). A process SIGKILLed while it holds
     its shared-memory port's lock leaves the senders to that port waiting (runs here froze
     other agents for seconds); over UDP a dead peer costs nothing but lost datagrams.
     Otherwise as the default. -->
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

  </profiles>
</dds>
