#include "core/models/reduced_network.hpp"

#include <sstream>

#include "core/error.hpp"

namespace wadc {

using Complex = std::complex<double>;

std::vector<std::pair<int, Complex>> LoadAdmittances(const Case& c, const PowerFlowResult& pf) {
  std::vector<std::pair<int, Complex>> loads;
  for (int i = 0; i < static_cast<int>(c.buses.size()); ++i) {
    const Complex s(pf.p_load(i), pf.q_load(i));
    if (s != 0.0) loads.emplace_back(i, std::conj(s) / (pf.vm(i) * pf.vm(i)));
  }
  return loads;
}

ReducedNetwork::ReducedNetwork(const Case& c, const PowerFlowResult& pf,
                               const Eigen::VectorXcd& source_impedance,
                               const NetworkChanges& changes)
    : num_sources_(static_cast<int>(c.generators.size())) {
  const std::vector<int> islanded = IslandedBuses(c, changes);
  if (!islanded.empty()) {
    std::ostringstream msg;
    msg << "the network is split: bus";
    for (int b : islanded) msg << ' ' << b;
    msg << " ha" << (islanded.size() > 1 ? "ve" : "s")
        << " no path to a generator (the branches out of service island them)";
    throw SolverError(msg.str());
  }
  NetworkChanges with_loads = changes;
  for (const auto& load : LoadAdmittances(c, pf)) with_loads.bus_shunts.push_back(load);
  const Eigen::MatrixXcd y_bus = BusAdmittance(c, with_loads);
  const int nb = static_cast<int>(c.buses.size());
  // Augment with one internal node per generator behind its source impedance.
  Eigen::MatrixXcd y = Eigen::MatrixXcd::Zero(nb + num_sources_, nb + num_sources_);
  y.topLeftCorner(nb, nb) = y_bus;
  std::vector<int> kept;
  for (int g = 0; g < num_sources_; ++g) {
    const int bus = c.BusIndex(c.generators[g].bus);
    const int node = nb + g;
    const Complex ys = 1.0 / source_impedance(g);
    y(node, node) += ys;
    y(bus, bus) += ys;
    y(node, bus) -= ys;
    y(bus, node) -= ys;
    kept.push_back(node);
  }
  low_voltage_pu_.resize(static_cast<int>(c.vscs.size()));
  for (int v = 0; v < static_cast<int>(c.vscs.size()); ++v) {
    kept.push_back(c.BusIndex(c.vscs[v].bus));
    low_voltage_pu_(v) = c.vscs[v].low_voltage_pu;
  }
  admittance_ = KronReduce(y, kept);
}

Complex ReducedNetwork::DeliveredPower(int vsc, Complex reference, double v_mag) const {
  const double limit = low_voltage_pu_(vsc);
  return v_mag >= limit ? reference : reference * (v_mag / limit);
}

NetworkSolution ReducedNetwork::Solve(const Eigen::VectorXcd& emf,
                                      const Eigen::VectorXcd& vsc_power,
                                      const Eigen::VectorXcd& vsc_voltage_guess) const {
  const int ns = num_sources_;
  const int nv = num_vscs();
  const auto y_vs = admittance_.bottomLeftCorner(nv, ns);
  const auto y_vv = admittance_.bottomRightCorner(nv, nv);
  // The sources' share of the VSC-bus currents is fixed during the iteration.
  const Eigen::VectorXcd i_sources = y_vs * emf;
  Eigen::VectorXcd v = vsc_voltage_guess;
  // Newton converges quadratically: once the mismatch is below kTolerancePu one more
  // iteration takes it to round-off (admittances here reach 1e3 pu, so no tighter test).
  constexpr double kTolerancePu = 1e-10;
  constexpr int kMaxIterations = 30;
  const double scale = nv > 0 ? std::max(1.0, vsc_power.cwiseAbs().maxCoeff()) : 1.0;
  bool polished = false;
  for (int it = 0; nv > 0 && !polished; ++it) {
    const Eigen::VectorXcd current = i_sources + y_vv * v;
    Eigen::VectorXd f(2 * nv);
    Eigen::MatrixXcd d_angle(nv, nv), d_magnitude(nv, nv);
    for (int k = 0; k < nv; ++k) {
      const double mag = std::abs(v(k));
      const Complex mismatch = v(k) * std::conj(current(k)) - DeliveredPower(k, vsc_power(k), mag);
      f(k) = mismatch.real();
      f(nv + k) = mismatch.imag();
      // dS_k/d(theta_j), dS_k/d|V_j| of S_k = V_k conj(I_k), as in PowerInjectionJacobian.
      for (int j = 0; j < nv; ++j) {
        const Complex unit_j = v(j) / std::abs(v(j));
        d_angle(k, j) = Complex(0.0, -1.0) * v(k) * std::conj(y_vv(k, j) * v(j));
        d_magnitude(k, j) = v(k) * std::conj(y_vv(k, j) * unit_j);
      }
      d_angle(k, k) += Complex(0.0, 1.0) * v(k) * std::conj(current(k));
      d_magnitude(k, k) += std::conj(current(k)) * v(k) / mag;
      if (mag < low_voltage_pu_(k)) d_magnitude(k, k) -= vsc_power(k) / low_voltage_pu_(k);
    }
    const double worst = f.lpNorm<Eigen::Infinity>();
    polished = worst <= kTolerancePu * scale;
    if (!polished && (it == kMaxIterations || !std::isfinite(worst))) {
      std::ostringstream msg;
      msg << "VSC bus voltages did not converge: mismatch " << worst << " pu after " << it
          << " Newton iterations";
      throw SolverError(msg.str());
    }
    Eigen::MatrixXd jac(2 * nv, 2 * nv);
    jac << d_angle.real(), d_magnitude.real(), d_angle.imag(), d_magnitude.imag();
    const Eigen::VectorXd dx = jac.partialPivLu().solve(-f);
    for (int k = 0; k < nv; ++k) {
      v(k) = std::polar(std::abs(v(k)) + dx(nv + k), std::arg(v(k)) + dx(k));
    }
  }
  const Eigen::VectorXcd source_current =
      admittance_.topLeftCorner(ns, ns) * emf + admittance_.topRightCorner(ns, nv) * v;
  return {source_current, v};
}

}  // namespace wadc
