// The exact costs of a structured gain on the design model x_{t+1} = A x_t + B u_t + xi'_t,
// u = -K x, and their gradients, with the perturbation's statistics following K (the gap
// pool of core/learning/gap_statistics) or frozen (the paper's offline statistics, Section
// III: W and m4 fixed, so Rc moves with K only through A_K). The risk reads eq. 10 with xi' i.i.d.
// as the paper has it: over the window of T steps,
//   T Rc = 4 tr(QWQ (S - Sigma0)) + (T - 1) [4 tr(QWQ X) + m4 - 4 tr((WQ)^2)],
// S = sum_t A_K^t Sigma0 A_K'^t the start's response and X = A_K X A_K' + W the stationary
// covariance the perturbation drives (x0 and xi' independent, zero mean, so M3 drops out).
// R0 is the design model's cost without delay. The optimizer's form takes S over the
// infinite horizon (its gradient is exact for that form); `window` takes S over the T steps.
#pragma once

#include <Eigen/Dense>

#include "core/learning/gap_statistics.hpp"
#include "core/mean_estimate.hpp"

namespace wadc {

struct DesignProblem {
  const Eigen::MatrixXd* a = nullptr;
  const Eigen::MatrixXd* b = nullptr;
  Eigen::VectorXd q;              // diagonal of Q, per state
  Eigen::VectorXd r;              // diagonal of R, per input
  Eigen::MatrixXd sigma0;         // E[x0 x0']
  int steps = 2000;               // T
  const GapPool* gaps = nullptr;  // the statistics follow K (null: no risk, unless frozen)
  // Frozen statistics instead (zero mean and M3, as a gap pool's are); `gaps` is then unused.
  const PerturbationStatistics* statistics = nullptr;
  int threads = 0;  // for the pool's samples (0: all cores; the same bits on any)

  bool has_risk() const { return gaps != nullptr || statistics != nullptr; }
};

struct DesignCost {
  double r0 = 0.0, state_cost = 0.0, input_cost = 0.0;
  double rc = 0.0;           // Rc (0 without gaps)
  double m4 = 0.0;           // of xi' under K
  bool stable = true;        // A - B K Schur-stable (else every cost is +inf)
  Eigen::MatrixXd gradient;  // of L = R0 + lambda (Rc - c), when asked (infinite horizon)
};

// L's value and, with `gradient`, its gradient (full matrix; mask it with the pattern).
DesignCost ExactDesignCost(const DesignProblem& p, const Eigen::MatrixXd& k, double lambda,
                           bool gradient, bool window);

// Rc over the window of gain k on `pool` (p's own pool ignored), with its jackknife standard
// error over the pool's groups of channel draws: what `wadc evaluate` prints.
Estimate RiskWithError(const DesignProblem& p, const GapPool& pool, const Eigen::MatrixXd& k);

// 4 tr(QWQ X) + m4 - 4 tr((WQ)^2): the per-step risk the stationary perturbation adds.
double StationaryRisk(const Eigen::MatrixXd& a_k, const PerturbationStatistics& s,
                      const Eigen::VectorXd& q);

}  // namespace wadc
