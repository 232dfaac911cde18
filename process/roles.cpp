#include "process/roles.hpp"

#include <algorithm>

#include "core/control/structured_gain.hpp"
#include "core/error.hpp"

namespace wadc::process {

AgentSpec AreaAgentSpec(const Scenario& s, int area_id) {
  const auto area = std::find_if(s.grid.areas.begin(), s.grid.areas.end(),
                                 [area_id](const Area& a) { return a.id == area_id; });
  if (area == s.grid.areas.end()) {
    std::string ids;
    for (const Area& a : s.grid.areas) ids += (ids.empty() ? "" : ", ") + std::to_string(a.id);
    throw InputError(s.case_file + ": no area " + std::to_string(area_id) + " (areas: " + ids + ")");
  }
  AgentSpec spec{"area-" + std::to_string(area_id), {}, {},
                 {"area_agent", "--area", std::to_string(area_id)}};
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
  return {"vsc-" + vsc_id, {}, {static_cast<int>(s.grid.generators.size()) + v},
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
    const bool used = std::any_of(agent.control_nodes.begin(), agent.control_nodes.end(),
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

}  // namespace wadc::process
