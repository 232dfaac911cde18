// The risk whose statistics follow the gain (core/learning/gap_statistics,
// core/learning/exact_design) and the converged designs (core/learning/design_optimizer), on the
// 3-machine case: the gradients match finite differences, the quadratic form matches Rc by its
// definition, the pool's W is the perturbation the channel makes, and a constrained optimum is no
// better than the free one.
#include <gtest/gtest.h>

#include "core/control/rollout.hpp"
#include "core/control/structured_gain.hpp"
#include "core/learning/channel_statistics.hpp"
#include "core/learning/design_optimizer.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/learning/statistics_file.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "tests/risk_by_definition.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

constexpr int kSteps = 300;

struct Small {
  Case c = LoadCase(test::Wscc9());
  LinearizedCase lc = LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  int ng = static_cast<int>(c.generators.size());
  Eigen::MatrixXd pattern = CommunicationPattern(c, true);
  Eigen::MatrixXd k0 =
      ReferenceLqrGain(c, lc.linear.a, lc.linear.b, Eigen::Vector4d::Ones(), 10.0, true, true);
  double amplitude = 0.1;

  GapPool Pool(const Eigen::MatrixXd& k, double loss, int draws, int kept) const {
    GapPoolOptions o;
    o.max_delay_s = 0.05;
    o.loss = loss;
    o.channel_draws = draws;
    o.steps = kSteps;
    o.amplitude = amplitude;
    o.kept_per_draw = kept;
    return BuildGapPool(lc.linear.a, lc.linear.b, k, ControlNodes(c, true), ng, o, 7);
  }
  DesignProblem Problem(const GapPool* pool) const {
    DesignProblem p;
    p.a = &lc.linear.a;
    p.b = &lc.linear.b;
    p.q = Eigen::VectorXd::Ones(lc.linear.a.rows());
    p.r = Eigen::VectorXd::Ones(lc.linear.b.cols());
    const Eigen::MatrixXd b_v = lc.linear.b.leftCols(ng);
    p.sigma0 = amplitude * amplitude * b_v * b_v.transpose();
    p.steps = kSteps;
    p.gaps = pool;
    return p;
  }
};

const Small& Case3() {
  static const Small s;
  return s;
}

double Lagrangian(const DesignProblem& p, const Eigen::MatrixXd& k, double lambda) {
  const DesignCost c = ExactDesignCost(p, k, lambda, false, false);
  return c.r0 + lambda * c.rc;
}

// The statistics of xi' on `pool` under k: frozen there, the paper's offline statistics.
PerturbationStatistics FrozenAt(const GapPool& pool, const Eigen::MatrixXd& k) {
  const Small& s = Case3();
  return PerturbationAt(pool, k, s.lc.linear.b.leftCols(k.rows()),
                        Eigen::VectorXd::Ones(s.lc.linear.a.rows()))
      .stats;
}

void ExpectGradientMatchesFiniteDifferences(const DesignProblem& p, double lambda) {
  const Small& s = Case3();
  const DesignCost c = ExactDesignCost(p, s.k0, lambda, true, false);
  ASSERT_TRUE(c.stable);
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    const Eigen::MatrixXd dir = SampleDirection(s.pattern, seed);
    const double h = 1e-5;
    const double fd =
        (Lagrangian(p, s.k0 + h * dir, lambda) - Lagrangian(p, s.k0 - h * dir, lambda)) / (2 * h);
    const double analytic = (c.gradient.array() * dir.array()).sum();
    EXPECT_NEAR(analytic, fd, 1e-5 * c.gradient.norm() + 1e-6 * std::abs(fd)) << "seed " << seed;
  }
}

TEST(ExactDesign, GradientMatchesFiniteDifferences) {
  const GapPool pool = Case3().Pool(Case3().k0, 0.0, 2, 30);
  const double rc = ExactDesignCost(Case3().Problem(&pool), Case3().k0, 0.0, false, false).rc;
  const double r0 = ExactDesignCost(Case3().Problem(&pool), Case3().k0, 0.0, false, false).r0;
  ExpectGradientMatchesFiniteDifferences(Case3().Problem(&pool), 0.0);
  // The risk weighs like R0.
  ExpectGradientMatchesFiniteDifferences(Case3().Problem(&pool), r0 / rc);
}

// Frozen (offline) statistics: W and m4 fixed, Rc moves with K only through A_K.
TEST(ExactDesign, GradientMatchesFiniteDifferencesOnFrozenStatistics) {
  const Small& s = Case3();
  const GapPool pool = s.Pool(s.k0, 0.0, 2, 30);
  const PerturbationStatistics frozen = FrozenAt(pool, s.k0);
  DesignProblem p = s.Problem(nullptr);
  p.statistics = &frozen;
  const DesignCost c = ExactDesignCost(p, s.k0, 0.0, false, false);
  ExpectGradientMatchesFiniteDifferences(p, c.r0 / c.rc);
}

// At the gain they were taken at, frozen statistics are the gain's own, so the two risks
// agree; away from it they part.
TEST(ExactDesign, FrozenStatisticsAreTheOwnAtTheirGain) {
  const Small& s = Case3();
  const GapPool pool = s.Pool(s.k0, 0.0, 4, 60);
  const PerturbationStatistics frozen = FrozenAt(pool, s.k0);
  DesignProblem own = s.Problem(&pool), offline = s.Problem(nullptr);
  offline.statistics = &frozen;
  const double rc_own = ExactDesignCost(own, s.k0, 0.0, false, true).rc;
  EXPECT_NEAR(ExactDesignCost(offline, s.k0, 0.0, false, true).rc, rc_own, 1e-9 * rc_own);
  const Eigen::MatrixXd k1 = 1.5 * s.k0;
  const double rc1_own = ExactDesignCost(own, k1, 0.0, false, true).rc;
  const double rc1_frozen = ExactDesignCost(offline, k1, 0.0, false, true).rc;
  EXPECT_GT(std::abs(rc1_own - rc1_frozen), 0.05 * rc1_own);
}

TEST(ExactDesign, GradientMatchesFiniteDifferencesWithLosses) {
  const GapPool pool = Case3().Pool(Case3().k0, 0.1, 2, 30);
  ASSERT_TRUE(pool.per_node);
  const double rc = ExactDesignCost(Case3().Problem(&pool), Case3().k0, 0.0, false, false).rc;
  ExpectGradientMatchesFiniteDifferences(Case3().Problem(&pool), 0.1 / rc);
}

// The pool's W is the covariance of what the channel adds to the dynamics: -B beta of eq. 7
// recorded along rollouts from random starts through random channels (an independent
// estimate; it agrees within its Monte Carlo error).
TEST(GapStatistics, PoolCovarianceIsThePerturbationTheChannelMakes) {
  const Small& s = Case3();
  const GapPool pool = s.Pool(s.k0, 0.0, 60, 30);
  const Eigen::VectorXd q = Eigen::VectorXd::Ones(s.lc.linear.a.rows());
  const GainPerturbation at_k = PerturbationAt(pool, s.k0, s.lc.linear.b, q);
  TrainingScenario ts;
  ts.window_s = kSteps * 0.01;
  ts.impulse_amplitude_pu = s.amplitude;
  ts.statistics_max_delay_s = 0.05;
  ts.statistics_runs = 3000;
  const PerturbationStatistics sampled = EstimatePerturbation(s.lc.linear, s.c, ts, s.k0, 9);
  const double tr_pool = (at_k.stats.w * q.asDiagonal()).trace();
  const double tr_sampled = (sampled.w * q.asDiagonal()).trace();
  EXPECT_NEAR(tr_pool, tr_sampled, 0.1 * tr_sampled);
  EXPECT_LE((at_k.stats.w - sampled.w).norm(), 0.2 * sampled.w.norm());
}

// Without losses the pool's rollouts run through a delay line per SG instead of every node's
// channel; a loss too small ever to happen sends the same draws through the channels (one
// gap per node): the same perturbation, to round-off, on every draw's every step.
TEST(GapStatistics, LosslessDelayLineIsTheChannel) {
  const Small& s = Case3();
  const GapPool line = s.Pool(s.k0, 0.0, 8, 30);
  const GapPool channels = s.Pool(s.k0, 1e-300, 8, 30);
  ASSERT_FALSE(line.per_node);
  ASSERT_TRUE(channels.per_node);
  const Eigen::VectorXd q = Eigen::VectorXd::Ones(s.lc.linear.a.rows());
  for (const Eigen::MatrixXd& k : {s.k0, Eigen::MatrixXd(1.7 * s.k0)}) {
    const Eigen::MatrixXd by_line = PerturbationAt(line, k, s.lc.linear.b, q).cov_y;
    const Eigen::MatrixXd by_channels = PerturbationAt(channels, k, s.lc.linear.b, q).cov_y;
    EXPECT_LE((by_line - by_channels).norm(), 1e-10 * by_channels.norm());
    EXPECT_GT(by_channels.norm(), 0.0);
  }
}

// Rc by its definition (tests/risk_by_definition.hpp) on a pool that keeps every step: the
// measure of the pool's draws, which the quadratic form's W and m4 then read exactly.
TEST(ExactDesign, RiskByDefinitionEqualsTheQuadraticForm) {
  const Small& s = Case3();
  const GapPool pool = s.Pool(s.k0, 0.0, 4, kSteps);
  const DesignProblem p = s.Problem(&pool);
  test::DefinitionOptions o;
  o.runs = 200;
  o.inner = 32;
  const Estimate by_definition = test::RiskByDefinition(p, s.k0, o);
  const double quadratic = ExactDesignCost(p, s.k0, 0.0, false, true).rc;
  EXPECT_LT(by_definition.standard_error, 0.04 * by_definition.mean);
  EXPECT_NEAR(quadratic, by_definition.mean, 0.1 * by_definition.mean)
      << "by definition " << by_definition.mean << " +- " << by_definition.standard_error;
}

// L-BFGS reaches a stationary point of R0; the risk-constrained optimum meets Rc <= c and its
// R0 is no lower than the free optimum's.
// c = `ratio` Rc of the free optimum.
void ExpectConstrainedOptimumNoBetterThanTheFreeOne(const DesignProblem& p, double ratio) {
  const Small& s = Case3();
  long count = 0;
  LbfgsOptions o;
  o.relative_gradient = 1e-5;
  o.relative_decrease = 0.0;  // the gradient test alone: a converged free optimum
  o.max_iterations = 20000;
  const MinimizeResult free = MinimizeLagrangian(p, s.k0, s.pattern, 0.0, o, &count, {});
  EXPECT_LE(free.gradient_norm, 1e-4 * free.start_gradient_norm);
  EXPECT_LE(free.cost.r0, ExactDesignCost(p, s.k0, 0.0, false, false).r0);
  RiskSearchOptions r;
  r.c = ratio * free.cost.rc;
  const RiskDesign risk = SolveRiskConstrained(p, free.k, s.pattern, r, o, &count, {});
  EXPECT_GT(risk.lambda, 0.0);
  EXPECT_LE(risk.result.cost.rc, r.c);
  EXPECT_GE(risk.result.cost.r0, free.cost.r0 * (1.0 - 1e-9));
  EXPECT_TRUE(((risk.result.k.array() != 0.0) <= (s.pattern.array() != 0.0)).all());
}

TEST(DesignOptimizer, ConstrainedOptimumIsNoBetterThanTheFreeOne) {
  const GapPool pool = Case3().Pool(Case3().k0, 0.0, 4, 60);
  ExpectConstrainedOptimumNoBetterThanTheFreeOne(Case3().Problem(&pool), 0.6);
}

TEST(DesignOptimizer, ConstrainedOptimumOnFrozenStatisticsIsNoBetterThanTheFreeOne) {
  const GapPool pool = Case3().Pool(Case3().k0, 0.0, 4, 60);
  const PerturbationStatistics frozen = FrozenAt(pool, Case3().k0);
  DesignProblem p = Case3().Problem(nullptr);
  p.statistics = &frozen;
  // Frozen, Rc keeps a part no gain moves ((T - 1) / T (m4 - 4 tr((WQ)^2))): a c far below
  // the free optimum's Rc may be out of reach.
  ExpectConstrainedOptimumNoBetterThanTheFreeOne(p, 0.95);
}

}  // namespace
}  // namespace wadc

namespace wadc {
namespace {

// The VSC-Risk gain this project shipped before its statistics followed the gain: trained
// against W, M3, m4 frozen at its risk-neutral start, it meets its c = 6.93e-7 with those,
// while the perturbation it makes itself gives an Rc orders of magnitude above c.
TEST(ReferenceLqr, VscWeightIsTheVscRatingScale) {
  // Scaling the VSC input columns by s and weighting those inputs by r is the design problem
  // of the unscaled model with weight r / s^2 on them: the same inputs u = s u', so the
  // scaled model's VSC rows are the other's divided by s and the SG rows are equal.
  const Small s;
  const int nv = static_cast<int>(s.lc.linear.b.cols()) - s.ng;
  ASSERT_GT(nv, 0);
  const double r = 10.0, scale = 3.0;
  Eigen::MatrixXd b_scaled = s.lc.linear.b;
  b_scaled.rightCols(nv) *= scale;
  const Eigen::Vector4d q = Eigen::Vector4d::Ones();
  const Eigen::MatrixXd k_scaled =
      ReferenceLqrGain(s.c, s.lc.linear.a, b_scaled, q, r, true, false);
  const Eigen::MatrixXd k_weighted =
      ReferenceLqrGain(s.c, s.lc.linear.a, s.lc.linear.b, q, r, true, false, r / (scale * scale));
  EXPECT_TRUE(k_scaled.topRows(s.ng).isApprox(k_weighted.topRows(s.ng), 1e-8));
  EXPECT_TRUE((scale * k_scaled.bottomRows(nv)).isApprox(k_weighted.bottomRows(nv), 1e-8));
  EXPECT_FALSE(k_weighted.isApprox(
      ReferenceLqrGain(s.c, s.lc.linear.a, s.lc.linear.b, q, r, true, false), 1e-3));
}

TEST(GapStatistics, FrozenStatisticsPassADesignItsOwnFail) {
  const std::string dir = test::SourcePath("tests/data/frozen_design");
  const Case c = LoadCase(test::Ieee68());
  const LinearizedCase lc = LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  const int ng = static_cast<int>(c.generators.size());
  const Eigen::MatrixXd k = LoadGain(dir + "/vsc-risk.csv", ng, static_cast<int>(c.vscs.size()));
  TrainingScenario s;
  s.case_file = test::Ieee68();
  s.risk_constrained = true;
  s.tolerance_c = 6.93e-7;
  s.statistics_runs = 4;
  const PerturbationStatistics frozen = LoadStatistics(dir);
  const double rc_frozen = TrainingObjective(lc.linear, ng, s, &frozen).EvaluateExpected(k).risk;
  const GapPool own = ScenarioGapPool(s, lc, k);
  const double rc_own = TrainingObjective(lc.linear, ng, s, nullptr, &own).EvaluateExpected(k).risk;
  EXPECT_LE(rc_frozen, s.tolerance_c);
  EXPECT_GT(rc_own, 100.0 * s.tolerance_c);
}

}  // namespace
}  // namespace wadc
