// An agent process of the distributed run: the PMU publishers of some SGs and the actuators
// of some control nodes (DESIGN.md). area_agent hosts its area's PMUs and SG exciter
// actuators, vsc_agent one VSC's actuator, pmu_publisher one PMU. They share this node.
#pragma once

#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "process/roles.hpp"

namespace wadc::comm {

// Serves until grid_sim's clock says the run finished or aborted, then writes
// <run_dir>/<name>.json (per link: the delay applied, the packets lost, the sample ages).
void RunAgent(const Scenario& s, const process::AgentSpec& spec, const std::string& run_dir);

}  // namespace wadc::comm
