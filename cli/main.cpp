// wadc: power flow, linearization, modes and simulation of WADC experiments.
#include "cli/commands.hpp"
#include "process/run_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wadc: communication-aware wide-area damping control simulator"};
  app.require_subcommand(1);
  wadc::cli::AddPowerFlowCommand(app);
  wadc::cli::AddLinearizeCommand(app);
  wadc::cli::AddModesCommand(app);
  wadc::cli::AddLqrCommand(app);
  wadc::cli::AddCostCommand(app);
  wadc::cli::AddSimulateCommand(app);
  wadc::cli::AddTrainCommand(app);
  wadc::cli::AddEvaluateCommand(app);
  wadc::cli::AddMarginCommand(app);
  wadc::cli::AddLaunchCommand(app);
  wadc::cli::AddShmCleanCommand(app);
  wadc::cli::AddReproduceCommand(app);
  wadc::cli::AddSecurityCommand(app);
  wadc::cli::AddImportCommand(app);
  wadc::cli::AddAreasCommand(app);
  wadc::cli::AddRecordCommand(app);
  wadc::cli::AddReplayCommand(app);
  wadc::cli::AddExportCommand(app);
  return wadc::process::RunApp(app, argc, argv);
}
