// vsc_agent SCENARIO --vsc ID: the active-power actuator of one VSC.
#include "agent/agent.hpp"
#include "process/roles.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vsc_agent: the active-power actuator of one VSC of a wadc-dds run"};
  std::string vsc;
  app.add_option("--vsc", vsc, "VSC id of the case (V1, V2, ...)")->required();
  return wadc::agent::AgentMain(app, argc, argv, [&](const wadc::Scenario& s) {
    return wadc::process::VscAgentSpec(s, vsc);
  });
}
