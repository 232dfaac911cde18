// grid_sim SCENARIO [--run-dir DIR] [--domain N]: serves the plant of a distributed run.
#include "grid_sim/grid_server.hpp"
#include "process/process_options.hpp"
#include "process/run_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"grid_sim: the plant of a wadc-dds run (measurements, commands, clock)"};
  wadc::process::ProcessOptions options;
  wadc::process::AddProcessOptions(app, &options);
  app.callback([&] { wadc::grid_sim::ServeRun(wadc::process::LoadProcessScenario(options), options.run_dir); });
  return wadc::process::RunApp(app, argc, argv);
}
