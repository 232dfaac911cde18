// Central differences: columns of the Jacobian of f at x0 along chosen coordinates.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace wadc {

// d f / d x_j at x0 for every j in `coordinates` (all when empty), one column each.
template <typename F>
Eigen::MatrixXd CentralDifferences(F&& f, const Eigen::VectorXd& x0, double step,
                                   const std::vector<int>& coordinates = {}) {
  const int n =
      coordinates.empty() ? static_cast<int>(x0.size()) : static_cast<int>(coordinates.size());
  Eigen::MatrixXd jac;
  for (int k = 0; k < n; ++k) {
    const int j = coordinates.empty() ? k : coordinates[k];
    Eigen::VectorXd plus = x0, minus = x0;
    plus(j) += step;
    minus(j) -= step;
    const Eigen::VectorXd column = (f(plus) - f(minus)) / (2.0 * step);
    if (k == 0) jac.resize(column.size(), n);
    jac.col(k) = column;
  }
  return jac;
}

}  // namespace wadc
