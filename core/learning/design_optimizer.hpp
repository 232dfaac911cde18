// Converged structured designs: L-BFGS on the free entries of K (the WAMS pattern) with the
// exact gradient of core/learning/exact_design, where plain gradient descent on this
// ill-conditioned problem creeps. A risk design is the KKT point of min R0 s.t. Rc <= c: the
// multiplier lambda is searched (bisection in log lambda) until Rc(K_lambda) meets c, and the gap
// pool that makes Rc follow K is rebuilt at the design it produced until Rc stops changing.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "core/learning/exact_design.hpp"

namespace wadc {

struct LbfgsOptions {
  int max_iterations = 4000;
  double relative_gradient = 1e-3;  // stop at |grad| <= this x `reference_gradient`
  // The gradient norm the tolerance is relative to: that of R0 at the design's start (0: the
  // start of this solve). Warm-started solves share it, so each stops at the same accuracy.
  double reference_gradient = 0.0;
  // Or stop when L fell by less than this fraction over the last `past` iterations: the
  // ill-conditioned tail, where the cost no longer moves in its sixth digit.
  double relative_decrease = 1e-6;
  int past = 30;
};

struct DesignIterate {
  long iteration = 0;  // L-BFGS iterations so far, over every lambda and refresh
  double lambda = 0.0;
  DesignCost cost;             // at the iterate (infinite horizon)
  double gradient_norm = 0.0;  // on the pattern
  double seconds = 0.0;
};
using DesignProgress = std::function<void(const DesignIterate&)>;

struct MinimizeResult {
  Eigen::MatrixXd k;
  int iterations = 0;
  double start_gradient_norm = 0.0, gradient_norm = 0.0;
  DesignCost cost;
};

// min over K on `pattern` of R0 + lambda Rc from a stabilizing k0.
MinimizeResult MinimizeLagrangian(const DesignProblem& p, const Eigen::MatrixXd& k0,
                                  const Eigen::MatrixXd& pattern, double lambda,
                                  const LbfgsOptions& o, long* iteration_count,
                                  const DesignProgress& progress);

// The first multiplier from the free optimum: lambda Rc = this share of R0 (the shipped risk
// designs end at 0.1 % to 1.5 %; the secant search goes from there).
constexpr double kFirstRiskWeight = 4e-3;

struct RiskSearchOptions {
  double c = 0.0;                    // the tolerance
  double relative_tolerance = 0.05;  // Rc within c (1 - tol, 1]
  int max_lambda_steps = 30;
  double lambda_start = 0.0;  // > 0: search from this lambda (no free solve first)
};

struct RiskDesign {
  MinimizeResult result;
  double lambda = 0.0;
  std::vector<std::pair<double, double>> lambda_rc;  // each lambda tried and Rc(K_lambda)
};

// A lambda (to the tolerance) whose minimizer meets (1 - tol) c < Rc <= c; lambda = 0 when
// the unconstrained minimizer already meets c (searched from `lambda_start` when given).
RiskDesign SolveRiskConstrained(const DesignProblem& p, const Eigen::MatrixXd& k0,
                                const Eigen::MatrixXd& pattern, const RiskSearchOptions& r,
                                const LbfgsOptions& o, long* iteration_count,
                                const DesignProgress& progress);

}  // namespace wadc
