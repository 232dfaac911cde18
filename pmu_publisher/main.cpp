// pmu_publisher SCENARIO --generator ID: one generator's PMU on its WAMS link, standalone.
#include "cli/commands.hpp"
#include "cli/process_options.hpp"
#include "comm/agent_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pmu_publisher: one generator's PMU of a wadc-dds run"};
  wadc::cli::ProcessOptions options;
  wadc::cli::AddProcessOptions(app, &options);
  std::string generator;
  app.add_option("--generator", generator, "generator id of the case (G1, G2, ...)")->required();
  app.callback([&] {
    const wadc::Scenario s = wadc::cli::LoadProcessScenario(options);
    wadc::comm::RunAgent(s, wadc::comm::PmuPublisherSpec(s, generator), options.run_dir);
  });
  return wadc::cli::RunApp(app, argc, argv);
}
