// area_agent SCENARIO --area K: the PMU publishers and SG exciter actuators of one area.
#include "agent/agent.hpp"
#include "process/roles.hpp"

int main(int argc, char** argv) {
  CLI::App app{"area_agent: the PMUs and SG actuators of one area of a wadc-dds run"};
  int area = 0;
  app.add_option("--area", area, "area id of the case")->required();
  return wadc::agent::AgentMain(app, argc, argv, [&](const wadc::Scenario& s) {
    return wadc::process::AreaAgentSpec(s, area);
  });
}
