// Rc by its definition, against which the tests hold the quadratic form of eq. 10
// (core/learning/exact_design): x_{t+1} = A_K x_t + xi'_t with xi' drawn i.i.d. from a gap
// pool (a sample D_s by its weight, w ~ N(0, I), xi' = -B y, y = a Kb D_s w), the
// conditional variance of x_{t+1}'Qx_{t+1} given x_t estimated by inner draws at every step
// of the window, averaged over the window and over starts: x0 ~ N(0, Sigma0) of the training
// disturbance plus the stationary perturbation-driven state, from a burn-in.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/learning/exact_design.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/mean_estimate.hpp"
#include "core/parallel.hpp"
#include "core/seeding.hpp"

namespace wadc::test {

struct DefinitionOptions {
  int runs = 128;  // independent runs (the standard error is over them)
  // x0 of a run, carried side by side through the same perturbations (each path is one of
  // the model's; sharing the draws makes the starts, whose x0 carries most of a run's
  // variance, cheap to average).
  int starts = 16;
  int inner = 16;  // draws of x_{t+1} given x_t per step, shared by the starts
  // The burn-in, the perturbation alone before the window, lasts until rho(A_K)^(2 L) is
  // below this: the stationary covariance reached to within it.
  double burn_in_residual = 1e-2;
  int threads = 1;
  std::uint64_t seed = 21;
};

// What the perturbation does through the inputs: xi' = -B y, y = Y_s w with Y_s = a Kb D_s
// formed once for every sample (Kb: K with each node's own SG masked), so that a draw costs
// one small product and B enters once per step (the path) and through H = B'QB (the costs).
//
// The inner draws sample s by importance: the variance of xi' sits in the few large gaps
// right after the impulse (40 to 90 of a shipped gain's 32,000 steps carry half of m4, 5 of
// the 3-machine test's 1,200), which draws by the measure p alone rarely meet. They are drawn
// from r = (p + p tau_s / tau) / 2, tau_s = E[y'Hy | s] = tr(Y_s'HY_s), tau = E_p tau_s, and
// weighted by p / r <= 2.
struct GapInputs {
  Eigen::MatrixXd y;  // Y_s side by side (inputs x factors * samples)
  int factors = 0;
  std::vector<double> measure;   // p: the pool's weights, normalized
  std::vector<double> proposal;  // r
  std::vector<double> ratio;     // p / r

  auto Sample(int s) const { return y.middleCols(static_cast<Eigen::Index>(s) * factors, factors); }

  GapInputs(const GapPool& pool, const Eigen::MatrixXd& k, const Eigen::MatrixXd& h)
      : y(pool.amplitude * k.cwiseProduct(pool.own_mask) * pool.gaps),
        factors(pool.factors),
        measure(pool.weight),
        proposal(pool.samples()),
        ratio(pool.samples()) {
    double total = 0.0, tau = 0.0;
    for (double w : measure) total += w;
    for (int s = 0; s < pool.samples(); ++s) {
      measure[s] /= total;
      proposal[s] = Sample(s).cwiseProduct(h * Sample(s)).sum();  // tau_s, for now
      tau += measure[s] * proposal[s];
    }
    for (int s = 0; s < pool.samples(); ++s) {
      proposal[s] = 0.5 * measure[s] * (1.0 + (tau > 0.0 ? proposal[s] / tau : 1.0));
      ratio[s] = measure[s] / proposal[s];
    }
  }
};

// Draws of y (columns) with their weights p / r.
struct InputDraws {
  Eigen::MatrixXd y;
  Eigen::ArrayXd weight;
};

class GapInputSampler {
 public:
  explicit GapInputSampler(const GapInputs& inputs)
      : inputs_(inputs),
        by_measure_(inputs.measure.begin(), inputs.measure.end()),
        by_proposal_(inputs.proposal.begin(), inputs.proposal.end()),
        w_(inputs.factors) {}

  // One y by the measure: the perturbation that moves the state.
  Eigen::VectorXd Draw(std::mt19937_64& rng) { return Of(by_measure_(rng), rng); }

  // `count` draws of y by the proposal, for the conditional variance.
  InputDraws DrawWeighted(int count, std::mt19937_64& rng) {
    InputDraws d{Eigen::MatrixXd(inputs_.y.rows(), count), Eigen::ArrayXd(count)};
    for (int j = 0; j < count; ++j) {
      const int s = by_proposal_(rng);
      d.y.col(j) = Of(s, rng);
      d.weight(j) = inputs_.ratio[s];
    }
    return d;
  }

 private:
  Eigen::VectorXd Of(int s, std::mt19937_64& rng) {
    for (int i = 0; i < w_.size(); ++i) w_(i) = normal_(rng);
    return inputs_.Sample(s) * w_;
  }

  const GapInputs& inputs_;
  std::discrete_distribution<int> by_measure_, by_proposal_;
  std::normal_distribution<double> normal_;
  Eigen::VectorXd w_;
};

// Sum over the rows (paths) of the unbiased variance of c under p from draws by r (columns)
// with weights p / r: E_p c^2 - (E_p c)^2, the square by its U-statistic (for equal weights,
// the sample variance).
inline double SummedWeightedVariance(const Eigen::ArrayXXd& c, const Eigen::ArrayXd& weight) {
  const double j = static_cast<double>(c.cols());
  const Eigen::ArrayXXd wc = c.rowwise() * weight.transpose();
  const Eigen::ArrayXd sum = wc.rowwise().sum();
  return (wc * c).sum() / j - (sum.square() - wc.square().rowwise().sum()).sum() / (j * (j - 1.0));
}

// x0 ~ N(0, Sigma0) as F n, n ~ N(0, I) (Sigma0 = a^2 B_V B_V' is singular: no Cholesky).
inline Eigen::MatrixXd CovarianceFactor(const Eigen::MatrixXd& sigma0) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma0);
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

// The closed loop the definition runs: A_K, B_K, H = B_K'QB_K and the start's factor.
struct DefinitionLoop {
  Eigen::MatrixXd a_k, b_k, h, x0_factor;
  Eigen::VectorXd q;
  int steps = 0, burn_in = 0;

  DefinitionLoop(const DesignProblem& p, const Eigen::MatrixXd& k, double burn_in_residual)
      : a_k(*p.a - p.b->leftCols(k.rows()) * k),
        b_k(p.b->leftCols(k.rows())),
        h(b_k.transpose() * p.q.asDiagonal() * b_k),
        x0_factor(CovarianceFactor(p.sigma0)),
        q(p.q),
        steps(p.steps) {
    const double rho = a_k.eigenvalues().cwiseAbs().maxCoeff();
    burn_in = static_cast<int>(std::ceil(std::log(burn_in_residual) / (2.0 * std::log(rho))));
  }
};

// 1/T sum_{t=0}^{T-2} Var(x_{t+1}'Qx_{t+1} | x_t) of a run, each variance by `inner` draws,
// averaged over the run's starts.
inline double ConditionalVarianceOfARun(const DefinitionLoop& loop, GapInputSampler& sampler,
                                        const DefinitionOptions& o, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(loop.a_k.rows());
  for (int t = 0; t < loop.burn_in; ++t) z = loop.a_k * z - loop.b_k * sampler.Draw(rng);
  Eigen::MatrixXd n(loop.x0_factor.cols(), o.starts);
  for (Eigen::Index i = 0; i < n.size(); ++i) n(i) = normal(rng);
  Eigen::MatrixXd x = (loop.x0_factor * n).colwise() + z;
  double sum = 0.0;
  for (int t = 0; t + 1 < loop.steps; ++t) {
    const Eigen::MatrixXd m = loop.a_k * x;
    const Eigen::MatrixXd g = 2.0 * loop.b_k.transpose() * loop.q.asDiagonal() * m;
    const InputDraws d = sampler.DrawWeighted(o.inner, rng);
    // x'Qx - m'Qm = -2 m'QBy + y'Hy (start by draw): the variance without the common m'Qm.
    const Eigen::RowVectorXd quadratic = (loop.h * d.y).cwiseProduct(d.y).colwise().sum();
    const Eigen::ArrayXXd cost = ((-g.transpose() * d.y).rowwise() + quadratic).array();
    sum += SummedWeightedVariance(cost, d.weight);
    x = m.colwise() - loop.b_k * sampler.Draw(rng);
  }
  return sum / (static_cast<double>(loop.steps) * o.starts);
}

// Rc of gain k by its definition on the pool p.gaps (one gap per node: no losses), with the
// standard error of the mean over the runs.
inline Estimate RiskByDefinition(const DesignProblem& p, const Eigen::MatrixXd& k,
                                 const DefinitionOptions& o) {
  EXPECT_FALSE(p.gaps->per_node) << "the definition's sampler reads one gap per node";
  const DefinitionLoop loop(p, k, o.burn_in_residual);
  const GapInputs inputs(*p.gaps, k, loop.h);
  std::vector<double> per_run(o.runs);
  ParallelFor(o.runs, o.threads, [&](int run) {
    std::mt19937_64 rng(DeriveSeed(o.seed, static_cast<std::uint64_t>(run)));
    GapInputSampler sampler(inputs);
    per_run[run] = ConditionalVarianceOfARun(loop, sampler, o, rng);
  });
  return MeanOf(per_run);
}

}  // namespace wadc::test
