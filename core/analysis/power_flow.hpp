// Newton-Raphson AC power flow (slack, PV, PQ buses) with the VSCs as constant-power
// injections, as the paper's operating point.
#pragma once

#include <Eigen/Dense>

#include "core/io/case.hpp"

namespace wadc {

struct PowerFlowOptions {
  double tolerance_pu = 1e-10;  // on the largest P or Q mismatch
  int max_iterations = 30;
};

struct PowerFlowResult {
  int iterations = 0;
  double max_mismatch_pu = 0.0;
  Eigen::VectorXd vm, va_rad;        // per bus, in the case's bus order
  Eigen::VectorXd p_gen, q_gen;      // per bus, generation (zero where none)
  Eigen::VectorXd p_load, q_load;    // per bus, constant-power load
  Eigen::VectorXd p_vsc, q_vsc;      // per bus, VSC injection

  Eigen::VectorXcd Voltage() const;  // complex bus voltages
};

// Throws SolverError when the iteration does not reach the tolerance, naming the
// iterations, the worst mismatch and the bus where it sits.
PowerFlowResult SolvePowerFlow(const Case& c, const PowerFlowOptions& options = {});

}  // namespace wadc
