// The participant profile of one host of a run across machines (a scenario's
// launch.hosts): what `wadc launch --host NAME` gives that host's processes instead of a
// hand-written file per host.
#pragma once

#include <string>
#include <vector>

#include "core/simulation/scenario.hpp"

namespace wadc::comm {

// Profile "wadc/participant": UDP on the host's own address only (no shared memory, nothing
// on another interface), every host's address an initial peer (no multicast needed), the
// participant ids of up to 32 processes a host probed. With `emulate_links`, the WAMS links
// emulated in each receiving transport (link_emulation.hpp) and intra-process delivery off,
// so that a host's own PMU frames reach its actuators through the transport as well.
std::string HostParticipantProfile(const std::vector<LaunchHost>& hosts, const LaunchHost& host,
                                   bool emulate_links);

}  // namespace wadc::comm
