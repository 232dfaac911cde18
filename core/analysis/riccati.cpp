#include "core/analysis/riccati.hpp"

#include <sstream>

#include "core/error.hpp"

namespace wadc {

Eigen::MatrixXd SolveDare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  const int n = static_cast<int>(a.rows());
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd ak = a;
  Eigen::MatrixXd gk = b * r.llt().solve(b.transpose());
  Eigen::MatrixXd hk = q;
  constexpr int kMaxIterations = 100;
  for (int it = 0; it < kMaxIterations; ++it) {
    const auto w = (identity + gk * hk).partialPivLu();
    const Eigen::MatrixXd w_ak = w.solve(ak);  // W^-1 A_k
    const Eigen::MatrixXd w_gk = w.solve(gk);  // W^-1 G_k
    const Eigen::MatrixXd h_next = hk + ak.transpose() * hk * w_ak;
    gk = gk + ak * w_gk * ak.transpose();
    ak = ak * w_ak;
    const double change = (h_next - hk).norm();
    hk = 0.5 * (h_next + h_next.transpose());
    if (!hk.allFinite()) break;
    if (change <= 1e-12 * hk.norm()) {
      // Converged doubling can still be the wrong solution when an unstable mode has no
      // input: only a stabilizing P is the answer.
      const Eigen::MatrixXd k = (r + b.transpose() * hk * b).ldlt().solve(b.transpose() * hk * a);
      const double radius =
          Eigen::EigenSolver<Eigen::MatrixXd>(a - b * k).eigenvalues().cwiseAbs().maxCoeff();
      if (radius < 1.0) return hk;
      break;
    }
  }
  std::ostringstream msg;
  msg << "the discrete Riccati equation did not converge in " << kMaxIterations
      << " doubling steps: (A, B) not stabilizable or (A, Q) not detectable";
  throw SolverError(msg.str());
}

Eigen::MatrixXd LqrGain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  const Eigen::MatrixXd p = SolveDare(a, b, q, r);
  return (r + b.transpose() * p * b).ldlt().solve(b.transpose() * p * a);
}

}  // namespace wadc
