// grid_sim's server: owns the plant, advances time, publishes the measurements and the clock,
// applies the actuators' commands, serves the scenario's gain on the policy topic.
#pragma once

#include <memory>
#include <string>

#include "core/simulation/scenario.hpp"

namespace wadc::grid_sim {

// The run's phases, in this order (grid_sim/main.cpp).
class GridServer {
 public:
  // Its participant and endpoints.
  GridServer(const Scenario& s, const std::string& run_dir);
  ~GridServer();

  // Publishes each control node's row of K, then waits until every agent of the case says
  // ready and every endpoint of a step is matched. Throws CommunicationError when they do
  // not come within startup_timeout_s, or one fails.
  void AwaitAgents();
  // Steps the plant to the horizon, a failure or a stop: step t's measurement out, its
  // commands in (lockstep: all, or the deadline; realtime: the freshest at the tick), the
  // fail-safe for a missing one.
  void Run();
  // Tells the agents the run ended, writes <run_dir>/trajectory.csv (the same format as
  // `wadc simulate`) and <run_dir>/grid_sim.json (deadline misses, fail-safe events,
  // timing), waits for the agents' last statuses. Throws SolverError when the plant failed
  // (loss of synchronism), naming when.
  void Finish();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wadc::grid_sim
