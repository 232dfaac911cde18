#include "core/learning/design_optimizer.hpp"

#include <LBFGS.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace wadc {
namespace {

Eigen::VectorXd FreeEntriesOf(const Eigen::MatrixXd& k, const Eigen::MatrixXd& pattern) {
  Eigen::VectorXd v((pattern.array() != 0.0).count());
  Eigen::Index n = 0;
  for (Eigen::Index j = 0; j < k.cols(); ++j) {
    for (Eigen::Index i = 0; i < k.rows(); ++i) {
      if (pattern(i, j) != 0.0) v(n++) = k(i, j);
    }
  }
  return v;
}

Eigen::MatrixXd GainOf(const Eigen::VectorXd& v, const Eigen::MatrixXd& pattern) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(pattern.rows(), pattern.cols());
  Eigen::Index n = 0;
  for (Eigen::Index j = 0; j < k.cols(); ++j) {
    for (Eigen::Index i = 0; i < k.rows(); ++i) {
      if (pattern(i, j) != 0.0) k(i, j) = v(n++);
    }
  }
  return k;
}

// L(K, lambda) on the free entries, for LBFGSpp; an unstable K costs +inf, which the line
// search backs away from.
class FreeEntryObjective {
 public:
  FreeEntryObjective(const DesignProblem& p, const Eigen::MatrixXd& pattern, double lambda,
                     long* count, const DesignProgress& progress)
      : p_(p), pattern_(pattern), lambda_(lambda), count_(count), progress_(progress),
        t0_(std::chrono::steady_clock::now()) {}

  double operator()(const Eigen::VectorXd& v, Eigen::VectorXd& grad) {
    const DesignCost c = ExactDesignCost(p_, GainOf(v, pattern_), lambda_, true, false);
    if (!c.stable) {
      grad.setZero();
      return kInfiniteCost;
    }
    const double value = c.r0 + lambda_ * c.rc;
    if (scale_ == 0.0) scale_ = value;  // L / L(start): the decrease test is then relative
    grad = FreeEntriesOf(c.gradient, pattern_) / scale_;
    if (value < best_value_) {
      best_value_ = value;
      best_ = v;
    }
    if (progress_) {
      progress_({(*count_)++, lambda_, c, grad.norm(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count()});
    }
    return value / scale_;
  }

  double scale() const { return scale_; }

 private:
  const DesignProblem& p_;
  const Eigen::MatrixXd& pattern_;
  double lambda_;
  long* count_;
  const DesignProgress& progress_;
  std::chrono::steady_clock::time_point t0_;
  double best_value_ = kInfiniteCost;
  double scale_ = 0.0;
  Eigen::VectorXd best_;

 public:
  // The best point evaluated: after a line search that gave up, the solver's own x may be a
  // trial point it rejected.
  const Eigen::VectorXd& best() const { return best_; }
};

}  // namespace

MinimizeResult MinimizeLagrangian(const DesignProblem& p, const Eigen::MatrixXd& k0,
                                  const Eigen::MatrixXd& pattern, double lambda,
                                  const LbfgsOptions& o, long* iteration_count,
                                  const DesignProgress& progress) {
  FreeEntryObjective f(p, pattern, lambda, iteration_count, progress);
  Eigen::VectorXd v = FreeEntriesOf(k0, pattern), g(v.size());
  MinimizeResult out;
  f(v, g);
  out.start_gradient_norm = g.norm() * f.scale();
  LBFGSpp::LBFGSParam<double> param;
  param.m = 20;
  param.epsilon = o.relative_gradient *
                  (o.reference_gradient > 0.0 ? o.reference_gradient : out.start_gradient_norm) / f.scale();
  param.epsilon_rel = 0.0;
  param.max_iterations = o.max_iterations;
  param.max_linesearch = 60;
  param.past = o.past;
  param.delta = o.relative_decrease;
  LBFGSpp::LBFGSSolver<double> solver(param);
  double value = 0.0;
  try {
    out.iterations = solver.minimize(f, v, value);
  } catch (const std::exception&) {
    out.iterations = -1;  // the line search found no decrease (round-off near the optimum)
  }
  out.k = GainOf(f.best(), pattern);
  out.cost = ExactDesignCost(p, out.k, lambda, true, false);
  out.gradient_norm = FreeEntriesOf(out.cost.gradient, pattern).norm();
  return out;
}

RiskDesign SolveRiskConstrained(const DesignProblem& p, const Eigen::MatrixXd& k0,
                                const Eigen::MatrixXd& pattern, const RiskSearchOptions& r,
                                const LbfgsOptions& o, long* iteration_count,
                                const DesignProgress& progress) {
  RiskDesign out;
  const auto solve = [&](const Eigen::MatrixXd& from, double lambda) {
    MinimizeResult m = MinimizeLagrangian(p, from, pattern, lambda, o, iteration_count, progress);
    out.lambda_rc.emplace_back(lambda, m.cost.rc);
    return m;
  };
  // From the caller's lambda (a previous pool's multiplier), else from the free optimum.
  double lo = 0.0, hi = r.lambda_start;
  MinimizeResult at_hi;
  if (hi <= 0.0) {
    at_hi = solve(k0, 0.0);
    if (at_hi.cost.rc <= r.c) {
      out.result = at_hi;
      return out;
    }
    hi = at_hi.cost.r0 / at_hi.cost.rc;  // where lambda Rc weighs like R0
  } else {
    at_hi.k = k0;
  }
  // Bracket: lambda x4 until Rc <= c.
  for (int step = 0; step < r.max_lambda_steps; ++step) {
    at_hi = solve(at_hi.k, hi);
    if (at_hi.cost.rc <= r.c) break;
    lo = hi;
    hi *= 4.0;
  }
  // Bisection in log lambda (down x4 while nothing below is known) to (1 - tol) c < Rc <= c.
  for (int step = 0; step < r.max_lambda_steps && at_hi.cost.rc < (1.0 - r.relative_tolerance) * r.c; ++step) {
    const double mid = lo > 0.0 ? std::sqrt(lo * hi) : hi / 4.0;
    MinimizeResult at_mid = solve(at_hi.k, mid);
    // A solve that stopped where it started (its gradient already within the tolerance) says
    // nothing about a smaller lambda: the multiplier is the last one that moved the design.
    if (at_mid.cost.rc <= r.c && at_mid.iterations <= 1) break;
    if (at_mid.cost.rc <= r.c) {
      hi = mid;
      at_hi = at_mid;
    } else {
      lo = mid;
    }
    if (lo > 0.0 && hi / lo < 1.0 + 1e-3) break;
  }
  out.lambda = hi;
  out.result = at_hi;
  return out;
}

}  // namespace wadc
