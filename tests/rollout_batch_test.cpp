// The rollout kernel (RolloutBatch, and TrainingObjective's evaluations through it) against
// Rollout, x_{t+1} = (A - B K) x_t in Eigen: the same costs to round-off (the same sums in
// another order), the same bits whatever the batch and the instruction set (what makes a rollout
// worker's evaluation in-process training's), and SGDmax ending at the same gain.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/control/rollout.hpp"
#include "core/control/structured_gain.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "tests/test_paths.hpp"
#include "tests/vsc68_case.hpp"

namespace wadc {
namespace {

// Round-off of sums of 2000 steps, far below any difference of the math.
constexpr double kRoundOff = 1e-12;

double Relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

void ExpectNear(const WindowCost& kernel, const WindowCost& eigen) {
  ASSERT_EQ(kernel.diverged, eigen.diverged);
  if (eigen.diverged) {
    EXPECT_EQ(kernel.r0(), kInfiniteCost);
    return;
  }
  EXPECT_LE(Relative(kernel.state_cost, eigen.state_cost), kRoundOff);
  EXPECT_LE(Relative(kernel.input_cost, eigen.input_cost), kRoundOff);
  EXPECT_LE(Relative(kernel.risk_form, eigen.risk_form), kRoundOff);
}

void ExpectSameBits(const WindowCost& a, const WindowCost& b) {
  EXPECT_EQ(a.diverged, b.diverged);
  EXPECT_EQ(a.state_cost, b.state_cost);
  EXPECT_EQ(a.input_cost, b.input_cost);
  EXPECT_EQ(a.risk_form, b.risk_form);
}

// Statistics of skewed samples, so that the risk form has its linear term (M3 != 0).
PerturbationStatistics SkewedStatistics(int states, const Eigen::VectorXd& q) {
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> skewed(1.0);
  Eigen::MatrixXd samples(states, 400);
  for (Eigen::Index j = 0; j < samples.cols(); ++j) {
    for (int i = 0; i < states; ++i) samples(i, j) = 1e-3 * (skewed(rng) - 1.0) * (i % 3 == 0);
  }
  return EstimateStatistics(samples, q);
}

// Gains, risk forms and disturbances of the 68-bus case, every sample one of each: perturbed
// LQR gains and a diverging one; no risk, a general form (M3 != 0) and an input one; three
// initial states with process noise.
struct Batch68 {
  Batch68() {
    const test::Vsc68& v = test::Case68();
    objective = std::make_unique<TrainingObjective>(v.lc.linear, 16, TrainingScenario{}, nullptr);
    for (std::uint64_t s = 0; s < 3; ++s)
      gains.push_back(v.k + 0.1 * SampleDirection(v.pattern, s));
    gains.push_back(-20.0 * v.pattern);  // strong positive feedback
    const Eigen::VectorXd& q = objective->spec().weights.q;
    const Eigen::MatrixXd b_k = v.lc.linear.b.leftCols(v.k.rows());
    const Eigen::MatrixXd cov_y = 1e-6 * Eigen::MatrixXd::Identity(v.k.rows(), v.k.rows());
    forms = {MakeRiskForm(SkewedStatistics(64, q)), InputRiskForm(b_k, cov_y)};
    TrainingScenario noisy;
    noisy.initial_states = 3;
    noisy.noise_std = 1e-3;
    disturbances = SampleDisturbances(v.lc.linear, 16, noisy, 11);
    const std::vector<const RiskForm*> risks{nullptr, &forms[0], &forms[1]};
    for (const Eigen::MatrixXd& k : gains) {
      for (const RiskForm* f : risks) {
        for (const Disturbance& d : disturbances) samples.push_back({&k, f, &d});
      }
    }
  }
  WindowCost ByEigen(const LoopSample& s) const {
    WindowSpec spec = objective->spec();
    spec.risk = s.risk;
    return Rollout(spec, *s.k, *s.d);
  }
  std::unique_ptr<TrainingObjective> objective;
  std::vector<Eigen::MatrixXd> gains;
  std::vector<RiskForm> forms;
  std::vector<Disturbance> disturbances;
  std::vector<LoopSample> samples;
};

const Batch68& Samples68() {
  static const Batch68 b;
  return b;
}

TEST(RolloutBatch, EqualsEigensRollout) {
  const Batch68& b = Samples68();
  const std::vector<WindowCost> kernel = RolloutBatch(b.objective->spec(), b.samples, 2);
  int diverged = 0;
  for (std::size_t i = 0; i < b.samples.size(); ++i) {
    SCOPED_TRACE(i);
    ExpectNear(kernel[i], b.ByEigen(b.samples[i]));
    diverged += kernel[i].diverged;
  }
  EXPECT_EQ(diverged, 9);  // the positive feedback's 3 forms x 3 starts, and only those
}

// A sample's costs are the same bits alone, at another place in another batch, on other
// threads and on every instruction set the CPU runs.
TEST(RolloutBatch, SameBitsWhateverTheBatch) {
  const Batch68& b = Samples68();
  const WindowSpec& spec = b.objective->spec();
  const std::vector<WindowCost> all = RolloutBatch(spec, b.samples, 2);
  std::vector<LoopSample> reversed(b.samples.rbegin(), b.samples.rend());
  const std::vector<WindowCost> backwards = RolloutBatch(spec, reversed, 1);
  for (std::size_t i = 0; i < b.samples.size(); ++i) {
    SCOPED_TRACE(i);
    ExpectSameBits(RolloutBatch(spec, {b.samples[i]}, 1).front(), all[i]);
    ExpectSameBits(backwards[b.samples.size() - 1 - i], all[i]);
  }
  for (rollout_kernel::Isa isa : rollout_kernel::SupportedIsas()) {
    SCOPED_TRACE(rollout_kernel::IsaName(isa));
    const std::vector<WindowCost> on_isa = RolloutBatch(spec, b.samples, 2, isa);
    for (std::size_t i = 0; i < b.samples.size(); ++i) ExpectSameBits(on_isa[i], all[i]);
  }
}

// States and inputs that are not whole packets (12 states, 3 inputs of the 3-machine case),
// and a window that is no whole number of chunks of steps.
TEST(RolloutBatch, PaddingLeavesTheCostsAsTheyAre) {
  const Case c = LoadCase(test::Wscc9());
  const LinearizedCase lc = LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  const Eigen::MatrixXd k =
      ReferenceLqrGain(c, lc.linear.a, lc.linear.b, Eigen::Vector4d::Ones(), 10.0, true, false);
  TrainingObjective objective(lc.linear, 3, TrainingScenario{}, nullptr);
  TrainingScenario noisy;
  noisy.noise_std = 1e-3;
  const std::vector<Disturbance> d = SampleDisturbances(lc.linear, 3, noisy, 5);
  const RiskForm form = MakeRiskForm(SkewedStatistics(12, objective.spec().weights.q));
  WindowSpec spec = objective.spec();
  spec.risk = &form;
  spec.steps = 125 * rollout_kernel::kChunkSteps - 1;
  ExpectNear(RolloutBatch(spec, {{&k, &form, &d.front()}}, 1).front(), Rollout(spec, k, d.front()));
}

TEST(RolloutBatch, InputRiskFormFactorsTheInputsW) {
  const test::Vsc68& v = test::Case68();
  const Eigen::MatrixXd b_k = v.lc.linear.b.leftCols(v.k.rows());
  Eigen::MatrixXd l = Eigen::MatrixXd::Random(v.k.rows(), v.k.rows());
  const Eigen::MatrixXd cov_y = l * l.transpose();
  const RiskForm form = InputRiskForm(b_k, cov_y);
  const Eigen::MatrixXd w = b_k * cov_y * b_k.transpose();
  EXPECT_LE((form.f * form.f.transpose() - w).norm(), kRoundOff * w.norm());
  EXPECT_EQ(form.m3.size(), w.rows());
  EXPECT_EQ(form.m3.norm(), 0.0);
}

// The training objective with the risk on the gap pool (statistics that follow the gain), on
// the 3-machine case.
struct RiskTraining {
  RiskTraining() {
    s.window_s = 3.0;
    s.impulse_amplitude_pu = 0.1;
    s.risk_constrained = true;
    s.tolerance_c = 1e-12;  // below the start's Rc: the Lagrangian carries the risk
    s.lambda_max = 1e6;
    s.statistics_runs = 2;
    s.statistics_kept_per_run = 20;
    s.statistics_zopg_samples = 16;
    s.sgdmax.samples = 20;
    s.sgdmax.step = 1e-3;
    s.sgdmax.threads = 2;
    k = ReferenceLqrGain(c, lc.linear.a, lc.linear.b, Eigen::Vector4d::Ones(), 10.0, true, true);
    pool = ScenarioGapPool(s, lc, k);
  }
  TrainingScenario s;
  Case c = LoadCase(test::Wscc9());
  LinearizedCase lc = LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  Eigen::MatrixXd k;
  GapPool pool;
};

void ExpectNear(const Evaluation& kernel, const Evaluation& eigen) {
  ExpectNear(kernel.cost, eigen.cost);
  if (eigen.cost.diverged) return;
  EXPECT_LE(Relative(kernel.risk, eigen.risk), kRoundOff);
  EXPECT_LE(Relative(kernel.lagrangian.value, eigen.lagrangian.value), kRoundOff);
  EXPECT_EQ(kernel.lagrangian.lambda, eigen.lagrangian.lambda);
}

TEST(TrainingObjective, TheKernelEvaluatesAsEigenAndAsAWorker) {
  const RiskTraining t;
  TrainingObjective kernel(t.lc.linear, 3, t.s, nullptr, &t.pool);
  TrainingObjective eigen(t.lc.linear, 3, t.s, nullptr, &t.pool);
  eigen.set_rollouts(TrainingObjective::Rollouts::kEigen);
  kernel.BeginIteration(21, 0);
  eigen.BeginIteration(21, 0);
  const Eigen::MatrixXd pattern = CommunicationPattern(t.c, true);
  std::vector<Eigen::MatrixXd> gains{t.k, -20.0 * pattern};  // and a closed loop unstable
  for (std::uint64_t s = 0; s < 4; ++s) gains.push_back(t.k + 0.1 * SampleDirection(pattern, s));
  const std::vector<Evaluation> all = kernel.EvaluateAll(gains, 2);
  for (std::size_t g = 0; g < gains.size(); ++g) {
    SCOPED_TRACE(g);
    ExpectNear(all[g], eigen.Evaluate(gains[g]));
    // What a rollout worker answers for the gain alone is the batch's, to the bit.
    const Evaluation worker = kernel.Evaluate(gains[g]);
    EXPECT_EQ(worker.lagrangian.value, all[g].lagrangian.value);
    EXPECT_EQ(worker.risk, all[g].risk);
  }
  EXPECT_TRUE(all[1].cost.diverged);
  EXPECT_GT(all[0].lagrangian.lambda, 0.0);
}

// 100 SGDmax iterations with ZOPG from the same start: K with the kernel's rollouts is K with
// Eigen's but for round-off, small beside how far K moved.
void ExpectSameGainAfter100Iterations(TrainingObjective& kernel, TrainingObjective& eigen,
                                      const Eigen::MatrixXd& k0, const Eigen::MatrixXd& pattern,
                                      const SgdmaxOptions& o) {
  eigen.set_rollouts(TrainingObjective::Rollouts::kEigen);
  Eigen::MatrixXd k_kernel = k0, k_eigen = k0;
  for (long j = 0; j < 100; ++j) {
    SgdmaxIteration(kernel, k_kernel, pattern, o, j);
    SgdmaxIteration(eigen, k_eigen, pattern, o, j);
  }
  const double moved = (k_eigen - k0).norm();
  EXPECT_GT(moved, 1e-6 * k0.norm());
  EXPECT_LE((k_kernel - k_eigen).norm(), 1e-9 * k_eigen.norm());
  EXPECT_LE((k_kernel - k_eigen).norm(), 1e-6 * moved);
}

TEST(Sgdmax, TheKernelEndsAtEigensGainOn68Bus) {
  const test::Vsc68& v = test::Case68();
  TrainingScenario s;
  s.window_s = 5.0;
  s.sgdmax.samples = 20;
  s.sgdmax.threads = 2;
  TrainingObjective kernel(v.lc.linear, 16, s, nullptr), eigen(v.lc.linear, 16, s, nullptr);
  ExpectSameGainAfter100Iterations(kernel, eigen, v.k, v.pattern, s.sgdmax);
}

TEST(Sgdmax, TheKernelEndsAtEigensGainWithTheRisk) {
  const RiskTraining t;
  TrainingObjective kernel(t.lc.linear, 3, t.s, nullptr, &t.pool);
  TrainingObjective eigen(t.lc.linear, 3, t.s, nullptr, &t.pool);
  ExpectSameGainAfter100Iterations(kernel, eigen, t.k, CommunicationPattern(t.c, true), t.s.sgdmax);
}

}  // namespace
}  // namespace wadc
