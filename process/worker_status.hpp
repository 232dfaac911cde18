// A worker's status sample (wadc/sim/status) as the worker pool reads it.
#pragma once

#include "idl/wadc.h"
#include "process/worker_pool.hpp"

namespace wadc::process {

inline WorkerSays SaysOf(msg::AgentState state) {
  switch (state) {
    case msg::kAgentReady:
      return WorkerSays::kReady;
    case msg::kAgentDone:
      return WorkerSays::kDone;
    default:
      return WorkerSays::kFailed;
  }
}

}  // namespace wadc::process
