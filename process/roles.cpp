#include "process/roles.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <string>

#include "core/control/structured_gain.hpp"
#include "core/control/wams_attack.hpp"
#include "core/error.hpp"

namespace wadc::process {

AgentSpec AreaAgentSpec(const Scenario& s, int area_id) {
  const auto area = std::find_if(s.grid.areas.begin(), s.grid.areas.end(),
                                 [area_id](const Area& a) { return a.id == area_id; });
  if (area == s.grid.areas.end()) {
    std::string ids;
    for (const Area& a : s.grid.areas) ids += (ids.empty() ? "" : ", ") + std::to_string(a.id);
    throw InputError(s.case_file + ": no area " + std::to_string(area_id) + " (areas: " + ids +
                     ")");
  }
  AgentSpec spec{
      "area-" + std::to_string(area_id), {}, {}, {"area_agent", "--area", std::to_string(area_id)}};
  for (int g = 0; g < static_cast<int>(s.grid.generators.size()); ++g) {
    if (s.grid.AreaOfGenerator(g) != area_id) continue;
    spec.pmu_generators.push_back(g);
    spec.control_nodes.push_back(g);  // the SG's exciter: node g in u's order
  }
  return spec;
}

AgentSpec VscAgentSpec(const Scenario& s, const std::string& vsc_id) {
  const int v = s.grid.VscIndex(vsc_id);
  if (v < 0) throw InputError(s.case_file + ": no VSC '" + vsc_id + "'");
  return {"vsc-" + vsc_id,
          {},
          {static_cast<int>(s.grid.generators.size()) + v},
          {"vsc_agent", "--vsc", vsc_id}};
}

AgentSpec PmuPublisherSpec(const Scenario& s, const std::string& generator_id) {
  const int g = s.grid.GeneratorIndex(generator_id);
  if (g < 0) throw InputError(s.case_file + ": no generator '" + generator_id + "'");
  return {"pmu-" + generator_id, {g}, {}, {"pmu_publisher", "--generator", generator_id}};
}

std::vector<AgentSpec> AllAgents(const Scenario& s) {
  std::vector<AgentSpec> all;
  for (const Area& a : s.grid.areas) all.push_back(AreaAgentSpec(s, a.id));
  for (const Vsc& v : s.grid.vscs) all.push_back(VscAgentSpec(s, v.id));
  return all;
}

std::vector<int> WamsAreas(const Scenario& s, const AgentSpec& agent) {
  const std::vector<ControlNode> nodes = ControlNodes(s.grid, true);
  std::vector<int> areas;
  for (const Area& a : s.grid.areas) {
    const bool used =
        std::any_of(agent.control_nodes.begin(), agent.control_nodes.end(),
                    [&](int l) { return s.grid.AreasCommunicate(nodes[l].area, a.id); });
    if (used) areas.push_back(a.id);
  }
  return areas;
}

int WamsReaders(const Scenario& s, int area_id) {
  int readers = 0;
  for (const AgentSpec& agent : AllAgents(s)) {
    const std::vector<int> areas = WamsAreas(s, agent);
    readers += std::count(areas.begin(), areas.end(), area_id) > 0;
  }
  return readers;
}

std::vector<std::string> RunProcessNames(const Scenario& s) {
  std::vector<std::string> names = {"grid_sim"};
  for (const AgentSpec& a : AllAgents(s)) names.push_back(a.name);
  return names;
}

void RequireHostsCoverRun(const Scenario& s) {
  if (s.launch.hosts.empty()) return;
  const std::vector<std::string> run = RunProcessNames(s);
  std::map<std::string, std::string> host_of;
  for (std::size_t h = 0; h < s.launch.hosts.size(); ++h) {
    const LaunchHost& host = s.launch.hosts[h];
    for (std::size_t p = 0; p < host.processes.size(); ++p) {
      const std::string& name = host.processes[p];
      const std::string field =
          s.file + ": launch.hosts[" + std::to_string(h) + "].processes[" + std::to_string(p) + "]";
      if (std::find(run.begin(), run.end(), name) == run.end()) {
        throw InputError(fmt::format("{}: unknown process '{}' (the run's: {})", field, name,
                                     fmt::join(run, ", ")));
      }
      if (host_of.count(name) > 0) {
        throw InputError(field + ": '" + name + "' is on host " + host_of[name] + " already");
      }
      host_of[name] = host.name;
    }
  }
  std::vector<std::string> nowhere;
  for (const std::string& name : run) {
    if (host_of.count(name) == 0) nowhere.push_back(name);
  }
  if (!nowhere.empty()) {
    throw InputError(
        fmt::format("{}: launch.hosts: no host runs {} (every process of the run is on one host)",
                    s.file, fmt::join(nowhere, ", ")));
  }
}

const LaunchHost& HostNamed(const Scenario& s, const std::string& name) {
  std::vector<std::string> names;
  for (const LaunchHost& h : s.launch.hosts) {
    if (h.name == name) return h;
    names.push_back(h.name);
  }
  if (names.empty())
    throw InputError(s.file + ": launch.hosts: no host '" + name +
                     "' (the scenario has no hosts section)");
  throw InputError(fmt::format("{}: launch.hosts: no host '{}' (hosts: {})", s.file, name,
                               fmt::join(names, ", ")));
}

long RestartReplaySteps(const Scenario& s) {
  const ChannelModel channel = ReceivingChannel(s, ScenarioLinks(s));
  long lag = 0;
  for (const WamsAttack& a : channel.attacks) lag = std::max(lag, a.LagSteps());
  return channel.max_delay_steps() + 1 + lag + kRestartLossRunSteps;
}

}  // namespace wadc::process
