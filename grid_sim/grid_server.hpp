// grid_sim's server: owns the plant, advances time, publishes the measurements and the clock,
// applies the actuators' commands, serves the scenario's gain on the policy topic.
#pragma once

#include <string>

#include "core/scenario.hpp"

namespace wadc::grid_sim {

// Runs the scenario in lockstep with the agents: writes <run_dir>/trajectory.csv (the same
// format as `wadc simulate`) and <run_dir>/grid_sim.json (deadline misses, fail-safe
// events, timing). Throws CommunicationError when the agents never become ready or one
// fails before the run, SolverError when the plant fails (loss of synchronism).
void ServeRun(const Scenario& s, const std::string& run_dir);

}  // namespace wadc::grid_sim
