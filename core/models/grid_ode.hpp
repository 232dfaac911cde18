// The grid as one ODE: the machine model with the network's algebraic equations reduced out
// exactly (Kron reduction plus a Newton solve of the VSC buses), x' = f(x, inputs).
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "core/models/machine_model.hpp"
#include "core/models/reduced_network.hpp"

namespace wadc {

struct GridInputs {
  MachineInputs machine;
  Eigen::VectorXcd vsc_power;  // absolute VSC injections P + jQ, pu
};

// What the network looks like at a state: terminal quantities of every generator.
struct GridSnapshot {
  Eigen::VectorXcd emf, source_current, terminal_voltage, vsc_voltage;
};

class GridOde {
 public:
  GridOde(std::shared_ptr<const MachineModel> model, ReducedNetwork network,
          Eigen::VectorXcd vsc_voltage_start);

  const MachineModel& model() const { return *model_; }
  const ReducedNetwork& network() const { return network_; }
  void SetNetwork(ReducedNetwork network) { network_ = std::move(network); }

  // Solves the network at x; the VSC voltages found become the next start (warm start).
  GridSnapshot Solve(const Eigen::VectorXd& x, const GridInputs& in) const;
  Eigen::VectorXd Derivatives(const Eigen::VectorXd& x, const GridInputs& in) const;

 private:
  std::shared_ptr<const MachineModel> model_;
  ReducedNetwork network_;
  mutable Eigen::VectorXcd vsc_voltage_guess_;
};

// The model's equilibrium refined by Newton steps on f(x) = 0 (least squares with the
// reference angle held: a common rotation leaves the Jacobian singular). The power-flow
// initialization leaves a residual from the Kron reduction's round-off that this
// benchmark's unstable open loop (Re lambda up to +0.78/s) would amplify over 20 s.
Eigen::VectorXd RefinedEquilibrium(const GridOde& grid, const GridInputs& in);

// Builds the reduced network for `model`'s sources and the case's VSCs at the power flow,
// with the power-flow VSC voltages as the Newton start.
GridOde MakeGridOde(const Case& c, const PowerFlowResult& pf,
                    std::shared_ptr<const MachineModel> model, const NetworkChanges& changes = {});

// The VSC injections of the power flow (p0 + j q0 of each VSC).
Eigen::VectorXcd NominalVscPower(const Case& c);

}  // namespace wadc
