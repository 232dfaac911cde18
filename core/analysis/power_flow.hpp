// Newton-Raphson AC power flow (slack, PV, PQ buses) with the VSCs as constant-power
// injections, as the paper's operating point.
#pragma once

#include <Eigen/Dense>

#include "core/io/case.hpp"
#include "core/io/power_flow_result.hpp"

namespace wadc {

struct PowerFlowOptions {
  double tolerance_pu = 1e-10;  // on the largest P or Q mismatch
  int max_iterations = 30;
};

// Throws SolverError when the iteration does not reach the tolerance, naming the
// iterations, the worst mismatch and the bus where it sits.
PowerFlowResult SolvePowerFlow(const Case& c, const PowerFlowOptions& options = {});

}  // namespace wadc
