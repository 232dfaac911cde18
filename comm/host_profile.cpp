#include "comm/host_profile.hpp"

#include <fmt/format.h>

#include "comm/link_emulation.hpp"

namespace wadc::comm {

std::string HostParticipantProfile(const std::vector<LaunchHost>& hosts, const LaunchHost& host,
                                   bool emulate_links) {
  std::string peers;
  for (const LaunchHost& h : hosts) {
    peers += fmt::format("            <locator><udpv4><address>{}</address></udpv4></locator>\n",
                         h.address);
  }
  const std::string library = emulate_links ? "  "
                                              "<library_settings><intraprocess_delivery>OFF</"
                                              "intraprocess_delivery></library_settings>\n"
                                            : "";
  const std::string emulation =
      emulate_links ? fmt::format(
                          "        <propertiesPolicy><properties>\n"
                          "          <property><name>{}</name><value>receive</value></property>\n"
                          "        </properties></propertiesPolicy>\n",
                          kLinkEmulationProperty)
                    : "";
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8" ?>
<!-- Written by wadc launch --host {name} from the scenario's launch.hosts. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
{library}  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wadc_host_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>{address}</address></interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wadc/participant" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>wadc_host_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
{emulation}        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
{peers}          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)",
                     fmt::arg("name", host.name), fmt::arg("library", library),
                     fmt::arg("address", host.address), fmt::arg("emulation", emulation),
                     fmt::arg("peers", peers));
}

}  // namespace wadc::comm
