#include "core/learning/design_optimizer.hpp"
#include "core/stopwatch.hpp"

#include <LBFGS.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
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
      : p_(p),
        pattern_(pattern),
        lambda_(lambda),
        count_(count),
        progress_(progress),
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
      progress_({(*count_)++, lambda_, c, grad.norm(), SecondsSince(t0_)});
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
                  (o.reference_gradient > 0.0 ? o.reference_gradient : out.start_gradient_norm) /
                  f.scale();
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

namespace {

// A multiplier tried and its minimizer.
struct LambdaPoint {
  double lambda = 0.0;
  MinimizeResult result;
};

// The next multiplier: Rc(K_lambda) falls with lambda, about as a power of it near the
// optimum, so the secant through the last two points in (log lambda, log Rc) aims at the
// middle of the accepted band; it is kept inside the bracket (bisection in log lambda where it
// leaves it) and grows or shrinks at most 10x a step while one side is unknown.
double NextLambda(const std::vector<LambdaPoint>& tried, const LambdaPoint* lo,
                  const LambdaPoint* hi, double target) {
  const LambdaPoint& last = tried.back();
  double slope = -1.0;  // Rc ~ 1/lambda until two multipliers say otherwise
  if (tried.size() >= 2 && tried[tried.size() - 2].lambda > 0.0) {
    const LambdaPoint& before = tried[tried.size() - 2];
    slope = std::log(last.result.cost.rc / before.result.cost.rc) /
            std::log(last.lambda / before.lambda);
  }
  double next = last.lambda * std::exp(std::log(target / last.result.cost.rc) / slope);
  if (!(slope < 0.0) || !std::isfinite(next))
    next = last.lambda * (last.result.cost.rc > target ? 4.0 : 0.25);
  const double lo_lambda = lo != nullptr ? lo->lambda : 0.0;
  if (lo_lambda > 0.0 && hi != nullptr) {
    if (!(next > lo_lambda && next < hi->lambda)) next = std::sqrt(lo_lambda * hi->lambda);
  } else if (hi != nullptr) {
    next = std::clamp(next, hi->lambda / 10.0, hi->lambda / 1.5);
  } else {
    next = std::clamp(next, last.lambda * 1.5, last.lambda * 10.0);
  }
  return next;
}

}  // namespace

RiskDesign SolveRiskConstrained(const DesignProblem& p, const Eigen::MatrixXd& k0,
                                const Eigen::MatrixXd& pattern, const RiskSearchOptions& r,
                                const LbfgsOptions& o, long* iteration_count,
                                const DesignProgress& progress) {
  RiskDesign out;
  std::vector<LambdaPoint> tried;
  // Each solve starts from the minimizer of the nearest multiplier tried (in log lambda).
  const auto solve = [&](double lambda) {
    const Eigen::MatrixXd* from = &k0;
    double distance = std::numeric_limits<double>::infinity();
    for (const LambdaPoint& t : tried) {
      const double d = t.lambda > 0.0 ? std::abs(std::log(t.lambda / lambda)) : 1e300;
      if (d <= distance) {
        distance = d;
        from = &t.result.k;
      }
    }
    tried.push_back(
        {lambda, MinimizeLagrangian(p, *from, pattern, lambda, o, iteration_count, progress)});
    out.lambda_rc.emplace_back(lambda, tried.back().result.cost.rc);
  };
  const auto meets = [&](const LambdaPoint& t) { return t.result.cost.rc <= r.c; };
  const double target = (1.0 - 0.5 * r.relative_tolerance) * r.c;
  double lambda = r.lambda_start;
  if (lambda <= 0.0) {  // from the free optimum: done if it meets c, else where lambda Rc is a
                        // small share of R0
    solve(0.0);
    if (meets(tried.back())) {
      out.result = tried.back().result;
      return out;
    }
    lambda = kFirstRiskWeight * tried.back().result.cost.r0 / tried.back().result.cost.rc;
  }
  std::optional<std::size_t> lo, hi;  // the largest lambda that fails c, the smallest that meets it
  for (int step = 0; step < r.max_lambda_steps; ++step) {
    solve(lambda);
    const std::size_t at = tried.size() - 1;
    const LambdaPoint& t = tried[at];
    if (meets(t)) {
      if (!hi || t.lambda < tried[*hi].lambda) hi = at;
      // Within the band, or a solve that stopped where it started (its gradient already
      // within the tolerance: a smaller lambda would not move the design either).
      if (t.result.cost.rc > (1.0 - r.relative_tolerance) * r.c || t.result.iterations <= 1) break;
    } else if (t.lambda > 0.0 && (!lo || t.lambda > tried[*lo].lambda)) {
      lo = at;
    }
    if (lo && hi && tried[*hi].lambda / tried[*lo].lambda < 1.0 + 1e-3) break;
    lambda = NextLambda(tried, lo ? &tried[*lo] : nullptr, hi ? &tried[*hi] : nullptr, target);
  }
  const LambdaPoint& chosen = hi ? tried[*hi] : tried.back();
  out.lambda = chosen.lambda;
  out.result = chosen.result;
  return out;
}

}  // namespace wadc
