// An operating point as the power flow solves it: plain data, so that the models it
// initializes need not know the solver (core/analysis/power_flow.hpp).
#pragma once

#include <Eigen/Dense>
#include <complex>

namespace wadc {

struct PowerFlowResult {
  int iterations = 0;
  double max_mismatch_pu = 0.0;
  Eigen::VectorXd vm, va_rad;      // per bus, in the case's bus order
  Eigen::VectorXd p_gen, q_gen;    // per bus, generation (zero where none)
  Eigen::VectorXd p_load, q_load;  // per bus, constant-power load
  Eigen::VectorXd p_vsc, q_vsc;    // per bus, VSC injection

  // The complex bus voltages.
  Eigen::VectorXcd Voltage() const {
    Eigen::VectorXcd v(vm.size());
    for (int i = 0; i < vm.size(); ++i) v(i) = std::polar(vm(i), va_rad(i));
    return v;
  }
};

}  // namespace wadc
