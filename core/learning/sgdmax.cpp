#include "core/learning/sgdmax.hpp"
#include "core/parallel.hpp"
#include "core/seeding.hpp"
#include "core/stopwatch.hpp"

#include <chrono>
#include <cmath>
#include <random>

namespace wadc {

std::uint64_t IterationSeed(std::uint64_t seed, long iteration) {
  return DeriveSeed(seed, static_cast<std::uint64_t>(iteration));
}

std::vector<Evaluation> Objective::EvaluateAll(const std::vector<Eigen::MatrixXd>& gains,
                                               int threads) const {
  std::vector<Evaluation> out(gains.size());
  ParallelFor(static_cast<int>(gains.size()), threads, [&](int s) { out[s] = Evaluate(gains[s]); });
  return out;
}

Eigen::MatrixXd SampleDirection(const Eigen::MatrixXd& pattern, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(pattern.rows(), pattern.cols());
  for (int j = 0; j < u.cols(); ++j) {
    for (int i = 0; i < u.rows(); ++i) {
      if (pattern(i, j) != 0.0) u(i, j) = normal(rng);
    }
  }
  return u / u.norm();
}

Eigen::MatrixXd ZeroOrderGradient(const Objective& objective, const Eigen::MatrixXd& k,
                                  const Eigen::MatrixXd& pattern, const Evaluation& at_k,
                                  const SgdmaxOptions& options, std::uint64_t iteration_seed,
                                  int* diverged_samples) {
  const int m = options.samples;
  std::vector<Eigen::MatrixXd> directions(m);
  for (int s = 0; s < m; ++s) {
    directions[s] =
        SampleDirection(pattern, DeriveSeed(iteration_seed, static_cast<std::uint64_t>(s)));
  }
  std::vector<Eigen::MatrixXd> perturbed(m);
  for (int s = 0; s < m; ++s) perturbed[s] = k + options.radius * directions[s];
  const std::vector<Evaluation> evaluations = objective.EvaluateAll(perturbed, options.threads);
  const double n_k = static_cast<double>((pattern.array() != 0.0).count());
  const double baseline = options.baseline ? at_k.lagrangian.value : 0.0;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(k.rows(), k.cols());
  int used = 0;
  *diverged_samples = 0;
  for (int s = 0; s < m; ++s) {  // in sample order: the sum does not depend on the threads
    const double value = evaluations[s].lagrangian.value;
    if (!std::isfinite(value)) {
      ++*diverged_samples;
      continue;
    }
    g += (n_k / options.radius) * (value - baseline) * directions[s];
    ++used;
  }
  return used > 0 ? Eigen::MatrixXd(g / used) : g;
}

IterationRecord SgdmaxIteration(Objective& objective, Eigen::MatrixXd& k,
                                const Eigen::MatrixXd& pattern, const SgdmaxOptions& options,
                                long iteration) {
  const auto t0 = std::chrono::steady_clock::now();
  IterationRecord rec;
  rec.iteration = iteration;
  const std::uint64_t seed = IterationSeed(options.seed, iteration);
  objective.BeginIteration(seed, iteration);
  rec.at_k = objective.Evaluate(k);
  rec.expected = objective.EvaluateExpected(k);
  if (!std::isfinite(rec.at_k.lagrangian.value)) {  // no baseline to measure against
    rec.step_rejected = true;
    rec.seconds = SecondsSince(t0);
    return rec;
  }
  const Eigen::MatrixXd g = options.exact_gradient
                                ? objective.ExactGradient(k, rec.at_k.lagrangian.lambda)
                                : ZeroOrderGradient(objective, k, pattern, rec.at_k, options, seed,
                                                    &rec.diverged_samples);
  rec.gradient_norm = g.norm();
  const Eigen::MatrixXd next = k - options.step * g.cwiseProduct(pattern);
  if (objective.Admissible(next)) {
    k = next;
  } else {
    rec.step_rejected = true;  // a diverging gain never becomes the iterate
  }
  rec.seconds = SecondsSince(t0);
  return rec;
}

}  // namespace wadc
