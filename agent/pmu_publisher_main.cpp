// pmu_publisher SCENARIO --generator ID: one generator's PMU on its WAMS link, standalone.
#include "agent/agent.hpp"
#include "process/roles.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pmu_publisher: one generator's PMU of a wadc-dds run"};
  std::string generator;
  app.add_option("--generator", generator, "generator id of the case (G1, G2, ...)")->required();
  return wadc::agent::AgentMain(app, argc, argv, [&](const wadc::Scenario& s) {
    return wadc::process::PmuPublisherSpec(s, generator);
  });
}
