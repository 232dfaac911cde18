#include "core/models/network.hpp"

#include <algorithm>
#include <numbers>

namespace wadc {

using Complex = std::complex<double>;

Eigen::MatrixXcd BusAdmittance(const Case& c, const NetworkChanges& changes) {
  const int n = static_cast<int>(c.buses.size());
  Eigen::MatrixXcd y = Eigen::MatrixXcd::Zero(n, n);
  for (int k = 0; k < static_cast<int>(c.branches.size()); ++k) {
    if (std::find(changes.branches_out.begin(), changes.branches_out.end(), k) !=
        changes.branches_out.end()) {
      continue;
    }
    const Branch& br = c.branches[k];
    const int f = c.BusIndex(br.from);
    const int t = c.BusIndex(br.to);
    const Complex ys = 1.0 / Complex(br.r, br.x);
    const Complex half_charging(0.0, br.b / 2.0);
    const Complex tap = std::polar(br.tap, br.shift_deg * std::numbers::pi / 180.0);
    y(f, f) += (ys + half_charging) / std::norm(tap);
    y(t, t) += ys + half_charging;
    y(f, t) -= ys / std::conj(tap);
    y(t, f) -= ys / tap;
  }
  for (int i = 0; i < n; ++i) y(i, i) += Complex(c.buses[i].g_shunt, c.buses[i].b_shunt);
  for (const auto& [bus, admittance] : changes.bus_shunts) y(bus, bus) += admittance;
  return y;
}

namespace {

// Which buses a path of in-service branches joins to any of `from` (bus indices).
std::vector<bool> Reached(const Case& c, const NetworkChanges& changes, std::vector<int> from) {
  const int n = static_cast<int>(c.buses.size());
  std::vector<std::vector<int>> neighbours(n);
  for (int k = 0; k < static_cast<int>(c.branches.size()); ++k) {
    if (std::find(changes.branches_out.begin(), changes.branches_out.end(), k) !=
        changes.branches_out.end()) {
      continue;
    }
    const int f = c.BusIndex(c.branches[k].from), t = c.BusIndex(c.branches[k].to);
    neighbours[f].push_back(t);
    neighbours[t].push_back(f);
  }
  std::vector<bool> reached(n, false);
  for (int b : from) reached[b] = true;
  while (!from.empty()) {
    const int b = from.back();
    from.pop_back();
    for (int m : neighbours[b]) {
      if (!reached[m]) {
        reached[m] = true;
        from.push_back(m);
      }
    }
  }
  return reached;
}

}  // namespace

std::vector<int> IslandedBuses(const Case& c, const NetworkChanges& changes) {
  std::vector<int> generator_buses;
  for (const Generator& g : c.generators) generator_buses.push_back(c.BusIndex(g.bus));
  const std::vector<bool> reached = Reached(c, changes, generator_buses);
  std::vector<int> islanded;
  for (std::size_t i = 0; i < reached.size(); ++i) {
    if (!reached[i]) islanded.push_back(c.buses[i].id);
  }
  return islanded;
}

bool Connected(const Case& c, const NetworkChanges& changes) {
  if (c.buses.empty()) return true;
  const std::vector<bool> reached = Reached(c, changes, {0});
  return std::all_of(reached.begin(), reached.end(), [](bool r) { return r; });
}

Eigen::VectorXcd PowerInjection(const Eigen::MatrixXcd& y, const Eigen::VectorXcd& v) {
  return v.cwiseProduct((y * v).conjugate());
}

InjectionJacobian PowerInjectionJacobian(const Eigen::MatrixXcd& y, const Eigen::VectorXcd& v) {
  const Eigen::VectorXcd current = y * v;
  const Eigen::VectorXcd unit = v.array() / v.array().abs();
  const auto diag_v = v.asDiagonal();
  InjectionJacobian j;
  j.d_angle = Complex(0.0, 1.0) * diag_v *
              (Eigen::MatrixXcd(current.asDiagonal()) - y * diag_v).conjugate();
  j.d_magnitude = diag_v * (y * unit.asDiagonal()).conjugate();
  j.d_magnitude.diagonal() += current.conjugate().cwiseProduct(unit);
  return j;
}

Eigen::MatrixXcd KronReduce(const Eigen::MatrixXcd& y, const std::vector<int>& kept) {
  const int n = static_cast<int>(y.rows());
  std::vector<int> eliminated;
  for (int i = 0; i < n; ++i) {
    if (std::find(kept.begin(), kept.end(), i) == kept.end()) eliminated.push_back(i);
  }
  const Eigen::MatrixXcd y_kk = y(kept, kept);
  if (eliminated.empty()) return y_kk;
  const Eigen::MatrixXcd y_ke = y(kept, eliminated);
  const Eigen::MatrixXcd y_ee = y(eliminated, eliminated);
  const Eigen::MatrixXcd y_ek = y(eliminated, kept);
  return y_kk - y_ke * y_ee.partialPivLu().solve(y_ek);
}

}  // namespace wadc
