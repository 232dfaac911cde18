#include "core/models/grid_ode.hpp"

#include "core/finite_difference.hpp"

namespace wadc {

GridOde::GridOde(std::shared_ptr<const MachineModel> model, ReducedNetwork network,
                 Eigen::VectorXcd vsc_voltage_start)
    : model_(std::move(model)),
      network_(std::move(network)),
      vsc_voltage_guess_(std::move(vsc_voltage_start)) {}

GridSnapshot GridOde::Solve(const Eigen::VectorXd& x, const GridInputs& in) const {
  GridSnapshot s;
  s.emf = model_->Emf(x);
  NetworkSolution sol = network_.Solve(s.emf, in.vsc_power, vsc_voltage_guess_);
  vsc_voltage_guess_ = sol.vsc_voltage;
  s.source_current = std::move(sol.source_current);
  s.vsc_voltage = std::move(sol.vsc_voltage);
  s.terminal_voltage = s.emf - model_->source_impedance().cwiseProduct(s.source_current);
  return s;
}

Eigen::VectorXd GridOde::Derivatives(const Eigen::VectorXd& x, const GridInputs& in) const {
  return model_->Derivatives(x, Solve(x, in).source_current, in.machine);
}

Eigen::VectorXd RefinedEquilibrium(const GridOde& grid, const GridInputs& in) {
  Eigen::VectorXd x = grid.model().equilibrium();
  const int n = static_cast<int>(x.size());
  // The common rotation of all angles is no change at all: hold the first generator's angle
  // (the reference) and solve the remaining least-squares problem, which has full rank.
  std::vector<int> free;
  for (int c = 0; c < n; ++c) {
    if (c != grid.model().first_state(0)) free.push_back(c);
  }
  constexpr double kStep = 1e-6;
  for (int it = 0; it < 2; ++it) {
    const Eigen::VectorXd f = grid.Derivatives(x, in);
    const Eigen::MatrixXd jac = CentralDifferences(
        [&](const Eigen::VectorXd& y) { return grid.Derivatives(y, in); }, x, kStep, free);
    const Eigen::VectorXd dx = jac.colPivHouseholderQr().solve(f);
    Eigen::VectorXd next = x;
    for (int k = 0; k < n - 1; ++k) next(free[k]) -= dx(k);
    if (grid.Derivatives(next, in).norm() >= f.norm()) break;
    x = next;
  }
  return x;
}

Eigen::VectorXcd NominalVscPower(const Case& c) {
  Eigen::VectorXcd s(static_cast<int>(c.vscs.size()));
  for (int v = 0; v < s.size(); ++v) s(v) = {c.vscs[v].p0, c.vscs[v].q0};
  return s;
}

GridOde MakeGridOde(const Case& c, const PowerFlowResult& pf,
                    std::shared_ptr<const MachineModel> model, const NetworkChanges& changes) {
  ReducedNetwork network(c, pf, model->source_impedance(), changes);
  Eigen::VectorXcd v0(static_cast<int>(c.vscs.size()));
  const Eigen::VectorXcd bus_v = pf.Voltage();
  for (int v = 0; v < v0.size(); ++v) v0(v) = bus_v(c.BusIndex(c.vscs[v].bus));
  return GridOde(std::move(model), std::move(network), v0);
}

}  // namespace wadc
