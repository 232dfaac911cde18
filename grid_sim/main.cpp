// grid_sim SCENARIO [--run-dir DIR] [--domain N]: serves the plant of a distributed run.
#include "cli/commands.hpp"
#include "cli/process_options.hpp"
#include "grid_sim/grid_server.hpp"

int main(int argc, char** argv) {
  CLI::App app{"grid_sim: the plant of a wadc-dds run (measurements, commands, clock)"};
  wadc::cli::ProcessOptions options;
  wadc::cli::AddProcessOptions(app, &options);
  app.callback([&] { wadc::grid_sim::ServeRun(wadc::cli::LoadProcessScenario(options), options.run_dir); });
  return wadc::cli::RunApp(app, argc, argv);
}
