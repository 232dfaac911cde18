// vsc_agent SCENARIO --vsc ID: the active-power actuator of one VSC.
#include "comm/agent_node.hpp"
#include "process/process_options.hpp"
#include "process/roles.hpp"
#include "process/run_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vsc_agent: the active-power actuator of one VSC of a wadc-dds run"};
  wadc::process::ProcessOptions options;
  wadc::process::AddProcessOptions(app, &options);
  std::string vsc;
  app.add_option("--vsc", vsc, "VSC id of the case (V1, V2, ...)")->required();
  app.callback([&] {
    const wadc::Scenario s = wadc::process::LoadProcessScenario(options);
    wadc::comm::RunAgent(s, wadc::process::VscAgentSpec(s, vsc), options.run_dir);
  });
  return wadc::process::RunApp(app, argc, argv);
}
