// The one way every wadc-dds process starts:
// `<process> SCENARIO [--run-dir DIR] [--domain N] [--participant XML] [--secure DIR]`
// plus its own selector (--area, --vsc, --generator). `wadc launch` starts them this way too.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "core/simulation/scenario.hpp"

namespace wadc::process {

struct ProcessOptions {
  std::string scenario;
  std::string run_dir = ".";
  int domain = -1;          // -1: the scenario's launch.domain
  std::string participant;  // empty: the scenario's launch.participant
  std::string secure;       // empty: no DDS Security
};

void AddProcessOptions(CLI::App& app, ProcessOptions* options);

// --secure DIR: the security folder of `wadc security init`; the process takes the identity
// of its own name there. Every process has it, those without ProcessOptions too.
void AddSecureOption(CLI::App& app, std::string* secure_dir);

// The scenario with its link profiles read, the domain override applied, the run folder made.
Scenario LoadProcessScenario(const ProcessOptions& options);

// A run's process (grid_sim, an agent) under the scheduling of `launch.scheduling`, before
// it makes its participant: Fast DDS's threads, made after, inherit it. Where the system
// refuses (no CAP_SYS_NICE, no rtprio limit) it says so and runs as it is.
void ApplyScheduling(const LaunchOptions& launch, const std::string& process_name);

}  // namespace wadc::process
