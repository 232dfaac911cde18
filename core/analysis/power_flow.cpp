#include "core/analysis/power_flow.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/models/network.hpp"

namespace wadc {

PowerFlowResult SolvePowerFlow(const Case& c, const PowerFlowOptions& options) {
  const int n = static_cast<int>(c.buses.size());
  const Eigen::MatrixXcd y = BusAdmittance(c);

  PowerFlowResult r;
  r.vm.resize(n);
  r.va_rad.resize(n);
  r.p_gen = r.q_gen = r.p_vsc = r.q_vsc = Eigen::VectorXd::Zero(n);
  r.p_load.resize(n);
  r.q_load.resize(n);
  std::vector<int> angle_unknowns, magnitude_unknowns;
  int slack = -1;
  for (int i = 0; i < n; ++i) {
    const Bus& b = c.buses[i];
    r.vm(i) = b.vm;
    r.va_rad(i) = b.type == BusType::kSlack ? b.va_deg * std::numbers::pi / 180.0 : 0.0;
    r.p_load(i) = b.p_load;
    r.q_load(i) = b.q_load;
    if (b.type == BusType::kPV) r.p_gen(i) = b.p_gen;
    if (b.type == BusType::kSlack) slack = i;
    if (b.type != BusType::kSlack) angle_unknowns.push_back(i);
    if (b.type == BusType::kPQ) magnitude_unknowns.push_back(i);
  }
  for (const Vsc& v : c.vscs) {
    const int i = c.BusIndex(v.bus);
    r.p_vsc(i) += v.p0;
    r.q_vsc(i) += v.q0;
  }
  const Eigen::VectorXd p_spec = r.p_gen - r.p_load + r.p_vsc;
  const Eigen::VectorXd q_spec = r.q_vsc - r.q_load;
  const int na = static_cast<int>(angle_unknowns.size());
  const int nm = static_cast<int>(magnitude_unknowns.size());

  auto mismatch = [&](const Eigen::VectorXcd& s) {
    Eigen::VectorXd f(na + nm);
    for (int k = 0; k < na; ++k) f(k) = s(angle_unknowns[k]).real() - p_spec(angle_unknowns[k]);
    for (int k = 0; k < nm; ++k) {
      f(na + k) = s(magnitude_unknowns[k]).imag() - q_spec(magnitude_unknowns[k]);
    }
    return f;
  };

  Eigen::VectorXcd v = r.Voltage();
  Eigen::VectorXd f = mismatch(PowerInjection(y, v));
  // Newton until the tolerance is met, then one more iteration: quadratic convergence takes
  // the mismatch to round-off, so that the dynamic models start at an exact equilibrium
  // (this benchmark's open loop is unstable and amplifies any residual).
  int it = 0;
  for (bool polished = false; it < options.max_iterations && !polished; ++it) {
    polished = f.lpNorm<Eigen::Infinity>() <= options.tolerance_pu;
    const InjectionJacobian j = PowerInjectionJacobian(y, v);
    Eigen::MatrixXd jac(na + nm, na + nm);
    jac << j.d_angle(angle_unknowns, angle_unknowns).real(),
        j.d_magnitude(angle_unknowns, magnitude_unknowns).real(),
        j.d_angle(magnitude_unknowns, angle_unknowns).imag(),
        j.d_magnitude(magnitude_unknowns, magnitude_unknowns).imag();
    const Eigen::VectorXd dx = jac.partialPivLu().solve(-f);
    if (!dx.allFinite()) break;
    for (int k = 0; k < na; ++k) r.va_rad(angle_unknowns[k]) += dx(k);
    for (int k = 0; k < nm; ++k) r.vm(magnitude_unknowns[k]) += dx(na + k);
    v = r.Voltage();
    f = mismatch(PowerInjection(y, v));
  }
  Eigen::Index worst = 0;
  r.max_mismatch_pu = f.cwiseAbs().maxCoeff(&worst);
  r.iterations = it;
  if (!(r.max_mismatch_pu <= options.tolerance_pu)) {
    const bool is_q = worst >= na;
    const int bus = is_q ? magnitude_unknowns[worst - na] : angle_unknowns[worst];
    std::ostringstream msg;
    msg << c.source_file << ": power flow did not converge after " << it
        << " iterations: worst mismatch " << r.max_mismatch_pu << " pu (" << (is_q ? "Q" : "P")
        << " at bus " << c.buses[bus].id << "), tolerance " << options.tolerance_pu << " pu";
    throw SolverError(msg.str());
  }
  // Generation balances what the network draws: slack P and Q, PV Q.
  const Eigen::VectorXcd s = PowerInjection(y, v);
  for (int i = 0; i < n; ++i) {
    if (c.buses[i].type == BusType::kPQ) continue;
    r.q_gen(i) = s(i).imag() + r.q_load(i) - r.q_vsc(i);
    if (i == slack) r.p_gen(i) = s(i).real() + r.p_load(i) - r.p_vsc(i);
  }
  return r;
}

}  // namespace wadc
