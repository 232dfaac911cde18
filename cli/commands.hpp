// Subcommands of `wadc`. Each Add* registers its options and its handler on the app.
#pragma once

#include <CLI/CLI.hpp>

namespace wadc::cli {

void AddPowerFlowCommand(CLI::App& app);
void AddLinearizeCommand(CLI::App& app);
void AddModesCommand(CLI::App& app);
void AddLqrCommand(CLI::App& app);
void AddCostCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddTrainCommand(CLI::App& app);
void AddEvaluateCommand(CLI::App& app);
void AddMarginCommand(CLI::App& app);
void AddLaunchCommand(CLI::App& app);
void AddShmCleanCommand(CLI::App& app);
void AddReproduceCommand(CLI::App& app);
void AddSecurityCommand(CLI::App& app);
void AddImportCommand(CLI::App& app);
void AddAreasCommand(CLI::App& app);
void AddRecordCommand(CLI::App& app);
void AddReplayCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);

}  // namespace wadc::cli
