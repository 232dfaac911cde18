// Network algebra: the bus admittance matrix, complex power injections and their
// derivatives (shared by the power flow and the linearization), Kron reduction.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/io/case.hpp"

namespace wadc {

// Changes of the network against the case file, in effect during a simulation interval.
struct NetworkChanges {
  std::vector<int> branches_out;                                 // indices into Case::branches
  std::vector<std::pair<int, std::complex<double>>> bus_shunts;  // (bus index, admittance pu)
};

// The bus admittance matrix, with branch pi models, taps, phase shifts and bus shunts.
// Loads are not in it.
Eigen::MatrixXcd BusAdmittance(const Case& c, const NetworkChanges& changes = {});

// Buses (ids) without a path of in-service branches to any generator: an outage that
// islands them leaves the network equations without a solution there.
std::vector<int> IslandedBuses(const Case& c, const NetworkChanges& changes);
// Whether every bus is joined to every other by in-service branches (one island).
bool Connected(const Case& c, const NetworkChanges& changes);

// S = diag(V) conj(Y V): the complex power injected into the network at every node.
Eigen::VectorXcd PowerInjection(const Eigen::MatrixXcd& y, const Eigen::VectorXcd& v);

// dS/d(angle) and dS/d(magnitude) of the nodal injections, analytic.
struct InjectionJacobian {
  Eigen::MatrixXcd d_angle;
  Eigen::MatrixXcd d_magnitude;
};
InjectionJacobian PowerInjectionJacobian(const Eigen::MatrixXcd& y, const Eigen::VectorXcd& v);

// Y_kk - Y_ke Y_ee^-1 Y_ek: the network seen from the `kept` nodes, all others eliminated.
// The kept nodes appear in the order given.
Eigen::MatrixXcd KronReduce(const Eigen::MatrixXcd& y, const std::vector<int>& kept);

}  // namespace wadc
