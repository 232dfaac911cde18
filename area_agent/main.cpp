// area_agent SCENARIO --area K: the PMU publishers and SG exciter actuators of one area.
#include "comm/agent_node.hpp"
#include "process/process_options.hpp"
#include "process/roles.hpp"
#include "process/run_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"area_agent: the PMUs and SG actuators of one area of a wadc-dds run"};
  wadc::process::ProcessOptions options;
  wadc::process::AddProcessOptions(app, &options);
  int area = 0;
  app.add_option("--area", area, "area id of the case")->required();
  app.callback([&] {
    const wadc::Scenario s = wadc::process::LoadProcessScenario(options);
    wadc::comm::RunAgent(s, wadc::process::AreaAgentSpec(s, area), options.run_dir);
  });
  return wadc::process::RunApp(app, argc, argv);
}
