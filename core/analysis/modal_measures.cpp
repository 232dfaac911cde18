#include "core/analysis/modal_measures.hpp"

#include "core/analysis/small_signal.hpp"

namespace wadc {

ModeShape ShapeOfMode(const Eigen::MatrixXd& a, std::complex<double> mu) {
  const Eigen::MatrixXcd a_c = a.cast<std::complex<double>>();
  ModeShape m;
  m.right = LeftEigenvector(a_c, mu);  // inverse iteration on A itself: the right vector
  const Eigen::VectorXcd w = LeftEigenvector(a_c.transpose(), mu);
  m.left = w / w.cwiseProduct(m.right).sum();  // w' v = 1 (no conjugate: w' A = mu w')
  m.state_participation = m.right.cwiseProduct(m.left).cwiseAbs();
  m.state_participation /= m.state_participation.sum();
  return m;
}

Eigen::VectorXd ModalControllability(const ModeShape& mode, const Eigen::MatrixXd& b) {
  return (mode.left.transpose() * b.cast<std::complex<double>>()).cwiseAbs().transpose();
}

}  // namespace wadc
