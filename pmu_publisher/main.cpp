// pmu_publisher SCENARIO --generator ID: one generator's PMU on its WAMS link, standalone.
#include "comm/agent_node.hpp"
#include "process/process_options.hpp"
#include "process/roles.hpp"
#include "process/run_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pmu_publisher: one generator's PMU of a wadc-dds run"};
  wadc::process::ProcessOptions options;
  wadc::process::AddProcessOptions(app, &options);
  std::string generator;
  app.add_option("--generator", generator, "generator id of the case (G1, G2, ...)")->required();
  app.callback([&] {
    const wadc::Scenario s = wadc::process::LoadProcessScenario(options);
    wadc::comm::RunAgent(s, wadc::process::PmuPublisherSpec(s, generator), options.run_dir);
  });
  return wadc::process::RunApp(app, argc, argv);
}
