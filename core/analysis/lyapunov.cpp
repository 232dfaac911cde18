#include "core/analysis/lyapunov.hpp"

#include "core/error.hpp"

namespace wadc {

Eigen::MatrixXd WindowGramian(const Eigen::MatrixXd& a, const Eigen::MatrixXd& m, long steps) {
  // Invariant: power = A^n, block = sum_{t<n} A'^t M A^t for the n of the current bit.
  Eigen::MatrixXd power = a, block = m;
  Eigen::MatrixXd total = Eigen::MatrixXd::Zero(a.rows(), a.cols());
  Eigen::MatrixXd offset = Eigen::MatrixXd::Identity(a.rows(), a.cols());  // A^(steps done)
  for (long n = 1, remaining = steps; remaining > 0; n <<= 1, remaining >>= 1) {
    if (remaining & 1) {
      total += offset.transpose() * block * offset;
      offset = power * offset;
    }
    if (remaining > 1) {
      block += power.transpose() * block * power;
      power = power * power;
    }
  }
  return total;
}

Eigen::MatrixXd DiscreteLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& m) {
  Eigen::MatrixXd p = m, power = a;
  for (int it = 0; it < 60; ++it) {  // Smith doubling: P_{2n} = P_n + A^n' P_n A^n
    const Eigen::MatrixXd add = power.transpose() * p * power;
    p += add;
    power = power * power;
    if (!p.allFinite()) break;
    if (add.norm() <= 1e-14 * p.norm()) return p;
  }
  throw SolverError("the discrete Lyapunov equation has no solution: A - B K is not stable");
}

ExactWindowCost ExpectedWindowCost(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                   const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma0,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& r,
                                   const Eigen::MatrixXd* w, long steps) {
  const Eigen::MatrixXd a_k = a - b.leftCols(k.rows()) * k;
  // S = sum_{t<T} E[x_t x_t'] = sum A_K^t Sigma0 A_K'^t; every cost is then tr(M S).
  const Eigen::MatrixXd s = WindowGramian(a_k.transpose(), sigma0, steps);
  const double t = static_cast<double>(steps);
  ExactWindowCost c;
  c.state_cost = (q.asDiagonal() * s).trace() / t;
  c.input_cost = (r.head(k.rows()).asDiagonal() * (k * s * k.transpose())).trace() / t;
  if (w != nullptr) {
    // From x_1 on (x_0 is given): S - Sigma0. The x'QM3 term has mean zero (E x_t = 0).
    c.risk_form = 4.0 * ((*w) * q.asDiagonal() * (s - sigma0) * q.asDiagonal()).trace() / t;
  }
  return c;
}

Eigen::MatrixXd ExactPolicyGradient(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                    const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma0,
                                    const Eigen::MatrixXd& q_lambda, const Eigen::VectorXd& r,
                                    long steps) {
  const Eigen::MatrixXd bk = b.leftCols(k.rows());
  const Eigen::MatrixXd a_k = a - bk * k;
  const Eigen::MatrixXd rr = r.head(k.rows()).asDiagonal();
  const Eigen::MatrixXd p = DiscreteLyapunov(a_k, q_lambda + k.transpose() * rr * k);
  const Eigen::MatrixXd sigma = DiscreteLyapunov(a_k.transpose(), sigma0);
  return 2.0 / static_cast<double>(steps) *
         ((rr + bk.transpose() * p * bk) * k - bk.transpose() * p * a) * sigma;
}

}  // namespace wadc
