// The expected infinite-horizon cost of a state feedback u = -K x on the discrete model
// x_{t+1} = A x_t + B u_t from x_0 ~ (0, Sigma0): E sum_{t>=0} (x_t'Q x_t + u_t'R u_t) =
// tr(Q X) + tr(R K X K'), X = sum_t E x_t x_t' the Lyapunov solution X = A_K X A_K' + Sigma0
// of A_K = A - B K, and where it is paid; for an unstable A_K, how fast it diverges instead.
#pragma once

#include <Eigen/Dense>

namespace wadc {

struct GainCost {
  bool stable = false;
  Eigen::VectorXd initial_state_cost;  // q_i Sigma0_ii: the t = 0 term, which no gain changes
  double fixed_cost() const { return initial_state_cost.sum(); }
  // Stable A_K:
  Eigen::VectorXd state_cost;    // q_i X_ii per state, over t >= 0
  Eigen::VectorXd input_energy;  // r_j (K X K')_jj per input row of K
  double total() const { return state_cost.sum() + input_energy.sum(); }
  double changeable() const { return total() - fixed_cost(); }
  // Unstable A_K: the fastest mode's growth rate log|z| / dt and each state's participation
  // |v_i w_i| in it.
  double growth_rate_per_s = 0.0;
  Eigen::VectorXd unstable_participation;
};

// q: Q's diagonal (one per state), r: R's diagonal (one per row of K), b's first k.rows()
// columns the inputs K drives.
GainCost InfiniteHorizonCost(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                             const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma0,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& r, double dt_s);

}  // namespace wadc
