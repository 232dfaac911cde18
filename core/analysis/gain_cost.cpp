#include "core/analysis/gain_cost.hpp"

#include <cmath>

#include "core/analysis/lyapunov.hpp"
#include "core/error.hpp"

namespace wadc {

GainCost InfiniteHorizonCost(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                             const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma0,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& r, double dt_s) {
  if (q.size() != a.rows() || r.size() != k.rows() || k.cols() != a.rows() || k.rows() > b.cols()) {
    throw InputError("InfiniteHorizonCost: A, B, K and the weights do not fit together");
  }
  const Eigen::MatrixXd a_k = a - b.leftCols(k.rows()) * k;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(a_k);
  Eigen::Index fastest = 0;
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff(&fastest);
  GainCost c;
  c.initial_state_cost = q.cwiseProduct(sigma0.diagonal());
  if (largest >= 1.0) {
    const Eigen::MatrixXcd v = eig.eigenvectors();
    const Eigen::VectorXcd w = v.inverse().row(fastest).transpose();
    c.growth_rate_per_s = std::log(largest) / dt_s;
    c.unstable_participation = v.col(fastest).cwiseProduct(w).cwiseAbs();
    return c;
  }
  const Eigen::MatrixXd x = DiscreteLyapunov(a_k.transpose(), sigma0);
  c.stable = true;
  c.state_cost = q.cwiseProduct(x.diagonal());
  c.input_energy = r.cwiseProduct((k * x * k.transpose()).diagonal());
  return c;
}

}  // namespace wadc
