// An agent process of the distributed run (docs/architecture.md): the PMU publishers of some
// SGs and the actuators of some control nodes, as its role (process/roles.hpp) says.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "core/simulation/scenario.hpp"
#include "process/roles.hpp"

namespace wadc::agent {

// The agent's phases, in this order (AgentMain).
class Agent {
 public:
  // Its participant and endpoints, its PMU publishers and its actuators, as `spec` says.
  Agent(const Scenario& s, const process::AgentSpec& spec);
  ~Agent();

  // Until grid_sim's clock says the run finished or aborted, or a stop: forwards each
  // measurement as PMU samples, says ready once its policy rows are in and its endpoints
  // matched, then commands every step the clock opens. Throws CommunicationError naming
  // what did not come when grid_sim does not start the run or falls silent.
  void Serve();
  // Writes <run_dir>/<name>.json (agent_report.hpp) and says it is done.
  void Finish(const std::string& run_dir);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The main of each agent program, beside its selector already on `app` (--area, --vsc,
// --generator): the options every process takes (process_options.hpp), then the Agent of
// the role `role` gives it in the loaded scenario, through its phases.
int AgentMain(CLI::App& app, int argc, char** argv,
              const std::function<process::AgentSpec(const Scenario&)>& role);

}  // namespace wadc::agent
