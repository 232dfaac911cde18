// The paper's costs over a finite window (section III, eqs. 6-11), for a gain K on the
// discrete linear model x_{t+1} = A x_t + B u_t + xi_t:
//   R0(K)  = 1/T sum_t E[x_t' Q x_t + u_t' R u_t],
//   Rc(K)  = 1/T sum_t E[(x_t' Q x_t - E[x_t' Q x_t | F_t])^2]       (mean-variance risk),
//          = 1/T sum_t E[4 x_t' Q W Q x_t + 4 x_t' Q M3] + m4 - 4 tr((W Q)^2)   (eq. 10),
//   L(K, lambda) = R0 + lambda (Rc - c),   Phi(K) = max over lambda in {0, Lambda}.
// W, M3, m4 are the statistics of the perturbation xi' (noise plus what the delays and
// losses add to the dynamics, -B beta of eq. 7). The window is finite, so every cost is finite for
// any K.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <vector>

namespace wadc {

// Moments of the zero-mean part e = xi' - mean of the perturbation (paper, below eq. 10).
struct PerturbationStatistics {
  Eigen::VectorXd mean;  // E[xi']
  Eigen::MatrixXd w;     // E[e e']
  Eigen::VectorXd m3;    // E[e e' Q e]
  double m4 = 0.0;       // E[(e' Q e - tr(W Q))^2]
};

// Estimates the statistics from samples (columns) with the state weight q (diagonal).
PerturbationStatistics EstimateStatistics(const Eigen::MatrixXd& samples, const Eigen::VectorXd& q);

struct CostWeights {
  Eigen::VectorXd q;  // diagonal of Q, per state
  Eigen::VectorXd r;  // diagonal of R, per input
};

// What one window of a closed loop costs, averaged over its T steps.
struct WindowCost {
  double state_cost = 0.0;  // 1/T sum x'Qx
  double input_cost = 0.0;  // 1/T sum u'Ru
  // 1/T sum_{t=1}^{T-1} 4 x_t'QWQx_t + 4 x_t'QM3 (0 without statistics): x_0 is given, its
  // cost has no variance; the risk is that of the costs the perturbations make random.
  double risk_form = 0.0;
  bool diverged = false;  // a state left the bound or became non-finite: costs are +inf

  double r0() const { return state_cost + input_cost; }
};

// The risk in the paper's units (eq. 10) over a window of T steps:
// Rc = risk_form + (T - 1) / T (m4 - 4 tr((WQ)^2)).
double RiskOf(const WindowCost& c, const PerturbationStatistics& s, const Eigen::VectorXd& q,
              int steps);

// L(K, lambda) and the max-oracle: lambda' = Lambda when Rc > c, else 0.
struct Lagrangian {
  double value = 0.0;
  double lambda = 0.0;
};
Lagrangian MaxOracle(const WindowCost& c, double risk, double tolerance_c, double lambda_max);

inline constexpr double kDivergenceBound = 1e6;  // |x| beyond this counts as diverged
inline constexpr double kInfiniteCost = std::numeric_limits<double>::infinity();

}  // namespace wadc
