// The network seen from the generators' internal nodes and the VSC buses: loads as constant
// admittances at the power-flow voltages, everything else eliminated by Kron reduction.
// The VSC buses stay because their injections are powers, not admittances.
#pragma once

#include <Eigen/Dense>

#include "core/io/case.hpp"
#include "core/io/power_flow_result.hpp"
#include "core/models/network.hpp"

namespace wadc {

struct NetworkSolution {
  Eigen::VectorXcd source_current;  // injected by each generator's internal source
  Eigen::VectorXcd vsc_voltage;     // at each VSC bus
};

class ReducedNetwork {
 public:
  // source_impedance(i) = r_a + j x of generator i's source (x'_d or x''_d).
  ReducedNetwork(const Case& c, const PowerFlowResult& pf, const Eigen::VectorXcd& source_impedance,
                 const NetworkChanges& changes = {});

  int num_sources() const { return num_sources_; }
  int num_vscs() const { return static_cast<int>(admittance_.rows()) - num_sources_; }
  // Kept nodes: the num_sources() internal nodes, then the VSC buses.
  const Eigen::MatrixXcd& admittance() const { return admittance_; }

  // Solves the VSC buses' power balance S_v(V) = S_ref for their voltages by Newton's
  // method, starting from `vsc_voltage_guess`. Throws SolverError when it fails.
  NetworkSolution Solve(const Eigen::VectorXcd& emf, const Eigen::VectorXcd& vsc_power,
                        const Eigen::VectorXcd& vsc_voltage_guess) const;

  // The VSC power actually delivered at voltage magnitude |v| (current-limited below
  // Vsc::low_voltage_pu).
  std::complex<double> DeliveredPower(int vsc, std::complex<double> reference, double v_mag) const;

 private:
  int num_sources_;
  Eigen::MatrixXcd admittance_;
  Eigen::VectorXd low_voltage_pu_;
};

// Constant-admittance equivalent of the case's loads at the power-flow voltages.
std::vector<std::pair<int, std::complex<double>>> LoadAdmittances(const Case& c,
                                                                  const PowerFlowResult& pf);

}  // namespace wadc
