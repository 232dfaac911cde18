// area_agent SCENARIO --area K: the PMU publishers and SG exciter actuators of one area.
#include "cli/commands.hpp"
#include "cli/process_options.hpp"
#include "comm/agent_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"area_agent: the PMUs and SG actuators of one area of a wadc-dds run"};
  wadc::cli::ProcessOptions options;
  wadc::cli::AddProcessOptions(app, &options);
  int area = 0;
  app.add_option("--area", area, "area id of the case")->required();
  app.callback([&] {
    const wadc::Scenario s = wadc::cli::LoadProcessScenario(options);
    wadc::comm::RunAgent(s, wadc::comm::AreaAgentSpec(s, area), options.run_dir);
  });
  return wadc::cli::RunApp(app, argc, argv);
}
