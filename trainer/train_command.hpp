// The trainer's command line, the same for `wadc train` and build/bin/trainer:
//   SCENARIO --out RUN [--workers N ...] | --resume RUN   trains one WADC design;
//   worker SCENARIO --name NAME                           one of its rollout workers.
#pragma once

#include <CLI/CLI.hpp>

namespace wadc::trainer {

// The training options and action on `cmd` (a subcommand of wadc, or the trainer itself).
void ConfigureTrain(CLI::App* cmd);
// `trainer worker`: answers a trainer's rollout requests over DDS.
void ConfigureRolloutWorker(CLI::App* cmd);

}  // namespace wadc::trainer
