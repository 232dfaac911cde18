<?xml version="1.0" encoding="UTF-8" ?>
<!-- The participant of every wadc-dds process by default: loopback and shared memory only.
     Fast DDS would otherwise listen on every interface and send discovery multicast out of
     all of them. A run across hosts names a participant file of its own (launch.participant
     or a process's --participant), e.g. one that whitelists the host's interface. -->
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
          <transport_id>wadc_shm</transport_id>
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

    <!-- A participant with DDS Security (a process's secure DIR, docs/security.md): the same
         but UDP loopback only. Over shared memory, Fast DDS 2.9.1's secure participants here
         left some pairs unmatched for good in 5 of 7 launches of equivalence.yaml (a loaded
         2-core machine); over UDP loopback every launch matched. -->
    <participant profile_name="wadc/participant/secure">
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
