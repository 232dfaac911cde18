// Exact expected costs of the noise-free closed loop x_{t+1} = A_K x_t, A_K = A - B K, from
// x_0 ~ (0, Sigma0): the window sum E sum_{t<T} x_t' M x_t = tr(Sigma0 Z_T) with
// Z_T = sum_{t<T} A_K'^t M A_K^t (by doubling, exact for any K), and the infinite-horizon
// Lyapunov solutions with the exact policy gradient (for a stable A_K only).
#pragma once

#include <Eigen/Dense>

namespace wadc {

// sum_{t<T} A'^t M A^t by binary doubling: O(log T) matrix products.
Eigen::MatrixXd WindowGramian(const Eigen::MatrixXd& a, const Eigen::MatrixXd& m, long steps);

// P = A' P A + M for a Schur-stable A (doubling); throws SolverError when A is not stable.
Eigen::MatrixXd DiscreteLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& m);

// The exact expectation of 1/T sum_{t<T} (x'Qx + u'Ru) and of the risk form
// 1/T sum 4 x'QWQx (with x0 zero-mean the linear term 4 x'QM3 has zero mean).
struct ExactWindowCost {
  double state_cost = 0.0, input_cost = 0.0, risk_form = 0.0;
};
ExactWindowCost ExpectedWindowCost(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                   const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma0,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& r,
                                   const Eigen::MatrixXd* w, long steps);

// The exact gradient of the infinite-horizon cost tr(P_K Sigma0) / T, with P_K the
// Lyapunov solution for Q + K'RK (plus 4 lambda QWQ): 2/T [(R + B'PB) K - B'PA] Sigma_K.
Eigen::MatrixXd ExactPolicyGradient(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                    const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma0,
                                    const Eigen::MatrixXd& q_lambda, const Eigen::VectorXd& r,
                                    long steps);

}  // namespace wadc
