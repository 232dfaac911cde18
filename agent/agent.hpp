// An agent process of the distributed run (docs/architecture.md): the PMU publishers of some
// SGs and the actuators of some control nodes, as its role (process/roles.hpp) says.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "core/scenario.hpp"
#include "process/roles.hpp"

namespace wadc::agent {

// Serves until grid_sim's clock says the run finished or aborted, then writes
// <run_dir>/<name>.json (agent_report.hpp). Throws CommunicationError naming what did not
// come when grid_sim does not start the run or falls silent.
void RunAgent(const Scenario& s, const process::AgentSpec& spec, const std::string& run_dir);

// The main of each agent program, beside its selector already on `app` (--area, --vsc,
// --generator): the options every process takes (process_options.hpp), then the agent of
// the role `role` gives it in the loaded scenario, until the run ends.
int AgentMain(CLI::App& app, int argc, char** argv,
              const std::function<process::AgentSpec(const Scenario&)>& role);

}  // namespace wadc::agent
