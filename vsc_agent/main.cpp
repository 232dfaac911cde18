// vsc_agent SCENARIO --vsc ID: the active-power actuator of one VSC.
#include "cli/commands.hpp"
#include "cli/process_options.hpp"
#include "comm/agent_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vsc_agent: the active-power actuator of one VSC of a wadc-dds run"};
  wadc::cli::ProcessOptions options;
  wadc::cli::AddProcessOptions(app, &options);
  std::string vsc;
  app.add_option("--vsc", vsc, "VSC id of the case (V1, V2, ...)")->required();
  app.callback([&] {
    const wadc::Scenario s = wadc::cli::LoadProcessScenario(options);
    wadc::comm::RunAgent(s, wadc::comm::VscAgentSpec(s, vsc), options.run_dir);
  });
  return wadc::cli::RunApp(app, argc, argv);
}
