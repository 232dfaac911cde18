// The roles of a case in a distributed run: which agent processes a full launch starts and
// what each hosts. area_agent hosts its area's PMUs and SG exciter actuators, vsc_agent one
// VSC's actuator, pmu_publisher one PMU. grid_sim waits for these by name; `wadc launch`
// starts them by their command.
#pragma once

#include <string>
#include <vector>

#include "core/simulation/scenario.hpp"

namespace wadc::process {

struct AgentSpec {
  std::string name;                  // "area-1", "vsc-V2", "pmu-G5": its status key and file names
  std::vector<int> pmu_generators;   // SGs whose PMU this process hosts
  std::vector<int> control_nodes;    // its control nodes, indices in u's order
  std::vector<std::string> command;  // how it starts: program and selector ("area_agent --area 1")
};

// Throw InputError naming the id and the case's ids when the id is unknown.
AgentSpec AreaAgentSpec(const Scenario& s, int area_id);
AgentSpec VscAgentSpec(const Scenario& s, const std::string& vsc_id);
AgentSpec PmuPublisherSpec(const Scenario& s, const std::string& generator_id);

// Every agent a full launch of the scenario starts, in a fixed order (areas, then VSCs).
std::vector<AgentSpec> AllAgents(const Scenario& s);

// The areas whose PMU frames an agent takes: those its control nodes' areas communicate
// with in the case's WAMS graph (the paper's sparsity pattern), ascending.
std::vector<int> WamsAreas(const Scenario& s, const AgentSpec& agent);
// How many agents of a full launch take area `area_id`'s PMU frames.
int WamsReaders(const Scenario& s, int area_id);

// The processes of a full launch by name: grid_sim, then AllAgents' names.
std::vector<std::string> RunProcessNames(const Scenario& s);

// Strict lockstep: the steps grid_sim sends a restarted agent again, up to the one the clock
// holds at (grid_server.cpp, ReplayTo): its actuators' channels hold the links' delays and
// the attacks' lags, and a sample lost on a link is held in its place (room for a run of
// kRestartLossRunSteps losses).
inline constexpr long kRestartLossRunSteps = 100;
long RestartReplaySteps(const Scenario& s);

// With `launch.hosts`: throws InputError naming the scenario and the field unless every
// process of the run is on exactly one host and every name listed is one of the run's.
void RequireHostsCoverRun(const Scenario& s);

// The host named `name` of `launch.hosts`; InputError naming the hosts there are otherwise.
const LaunchHost& HostNamed(const Scenario& s, const std::string& name);

}  // namespace wadc::process
