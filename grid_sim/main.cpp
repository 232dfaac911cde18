// grid_sim SCENARIO [--run-dir DIR] [--domain N] [--participant XML]: the plant of a
// distributed run (docs/architecture.md). It joins the domain, serves the gain and waits for
// the agents, steps the plant with their commands, then writes the run's results.
#include "grid_sim/grid_server.hpp"
#include "process/process_options.hpp"
#include "process/run_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"grid_sim: the plant of a wadc-dds run (measurements, commands, clock)"};
  wadc::process::ProcessOptions options;
  wadc::process::AddProcessOptions(app, &options);
  app.callback([&] {
    const wadc::Scenario s = wadc::process::LoadProcessScenario(options);
    wadc::process::ApplyScheduling(s.launch, "grid_sim");
    wadc::grid_sim::GridServer server(s, options.run_dir);
    server.AwaitAgents();
    server.Run();
    server.Finish();
    wadc::process::BoundTeardown("grid_sim", std::chrono::seconds(10));
  });
  return wadc::process::RunApp(app, argc, argv);
}
