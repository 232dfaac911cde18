#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/analysis/lyapunov.hpp"
#include "core/analysis/riccati.hpp"
#include "core/control/rollout.hpp"
#include "core/control/structured_gain.hpp"
#include "core/control/wams_channel.hpp"
#include "core/control/window_cost.hpp"
#include "core/error.hpp"
#include "core/io/matrix_io.hpp"
#include "core/learning/exact_design.hpp"
#include "core/learning/gap_statistics.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/learning/statistics_file.hpp"
#include "core/learning/training.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

TEST(StructuredGain, PatternFollowsThePapersAreaGraph) {
  const Case c = LoadCase(test::Ieee68());
  const Eigen::MatrixXd p = CommunicationPattern(c, true);
  ASSERT_EQ(p.rows(), 19);
  ASSERT_EQ(p.cols(), 64);
  auto sees = [&](int row, int generator) { return p(row, 4 * generator) != 0.0; };
  for (int g = 0; g < 16; ++g) {
    EXPECT_TRUE(sees(9, g)) << "G10 (area 2) sees every area";
    EXPECT_EQ(sees(0, g), g < 13) << "G1 (area 1) sees areas 1 and 2 only";
  }
  EXPECT_FALSE(sees(13, 0));      // G14 (area 3) does not see area 1
  EXPECT_TRUE(sees(13, 14));      // ... but sees area 4 (G15)
  EXPECT_FALSE(sees(13, 15));     // ... and not area 5 (G16)
  EXPECT_TRUE(sees(17, 15));      // V2 at bus 42 (area 4) sees area 5
  EXPECT_FALSE(sees(16, 14));     // V1 at bus 20 (area 1) does not see area 4
  for (int l = 0; l < 19; ++l) {  // whole 4-state blocks
    for (int g = 0; g < 16; ++g) EXPECT_EQ(p.block(l, 4 * g, 1, 4).sum(), 4.0 * sees(l, g));
  }
}

TEST(WamsChannel, DelaysRemoteStatesAndKeepsTheOwnOneLocal) {
  const Case c = LoadCase(test::Wscc9());
  ChannelModel m;
  m.delay_steps = {3, 0, 5};
  m.loss_probability = {0, 0, 0};
  WamsChannel channel(ControlNodes(c, true), m, 3);
  std::vector<Eigen::VectorXd> sent;
  for (int t = 0; t < 12; ++t) {
    sent.push_back(Eigen::VectorXd::Constant(12, t + 1.0));
    channel.Publish(sent.back());
    // Node 1 (G2) sees its own state now, G1's from 3 steps ago, G3's from 5 steps ago.
    const Eigen::VectorXd& x = channel.Received(1);
    EXPECT_EQ(x(4), t + 1.0);
    EXPECT_EQ(x(0), t >= 3 ? t - 3 + 1.0 : 0.0);
    EXPECT_EQ(x(8), t >= 5 ? t - 5 + 1.0 : 0.0);
    // The VSC node (no own SG) sees G2 undelayed only because h_2 = 0.
    EXPECT_EQ(channel.Received(3)(4), t + 1.0);
  }
}

TEST(WamsChannel, LossesAreBernoulliWithHoldLast) {
  ChannelModel m;
  m.delay_steps = {0, 0};
  m.loss_probability = {0.2, 0.2};
  m.seed = 7;
  int lost = 0;
  const int n = 200000;
  for (int t = 0; t < n; ++t) lost += PacketLost(m, 1, 0, t);
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2, 4.0 * std::sqrt(0.2 * 0.8 / n));
  // Reproducible by any process: the same link and step give the same draw.
  EXPECT_EQ(PacketLost(m, 1, 0, 12345), PacketLost(m, 1, 0, 12345));
  std::vector<ControlNode> nodes = {{"a", 1, 0}, {"b", 1, 1}};
  WamsChannel channel(nodes, m, 2);
  Eigen::VectorXd held = Eigen::VectorXd::Zero(8);
  for (int t = 0; t < 200; ++t) {
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(8, t + 1.0);
    channel.Publish(x);
    if (!PacketLost(m, 1, 0, t)) held.head(4) = x.head(4);
    EXPECT_EQ(channel.Received(1).head(4), held.head(4)) << t;
  }
}

// What the DDS actuators rely on: samples in any order, a PMU's invalid sample dropped like a
// lost one, a node that joins late, a sample that will never come.
TEST(NodeChannel, OrderInvalidSamplesLateJoinAndSkips) {
  ChannelModel m;
  m.delay_steps = {2, 0};
  m.loss_probability = {0.0, 0.0};
  const ControlNode node{"b", 1, 1};  // owns SG 1; SG 0 arrives 2 steps late
  NodeChannel channel(node, 1, m, 2);
  const auto state = [](double v) { return Eigen::Vector4d::Constant(v); };
  channel.Receive(0, 1, state(11.0));  // step 1 before step 0
  channel.Receive(0, 0, state(10.0));
  EXPECT_TRUE(channel.HasArrived(0, 2));
  EXPECT_TRUE(channel.HasArrived(0, 3));
  EXPECT_FALSE(channel.HasArrived(0, 4));
  channel.Advance(2);
  EXPECT_EQ(channel.held()(0), 10.0);  // SG 0's state of step 0
  EXPECT_EQ(channel.HeldStep(0), 0);
  channel.Receive(0, 2, state(std::nan("")));  // invalid: held like a lost one
  channel.Advance(3);
  channel.Advance(4);
  EXPECT_EQ(channel.held()(0), 11.0);
  EXPECT_EQ(channel.HeldStep(0), 1);
  channel.Receive(0, 4, state(14.0));  // step 3 never comes
  EXPECT_FALSE(channel.HasArrived(0, 5));
  EXPECT_TRUE(channel.WasSkipped(0, 5));
  EXPECT_FALSE(channel.WasSkipped(0, 6));

  NodeChannel late(node, 1, m, 2);
  late.StartAt(100);  // joined at step 100: what was sent before is not waited for
  EXPECT_TRUE(late.HasArrived(0, 101));
  EXPECT_FALSE(late.HasArrived(1, 100));
  late.Receive(1, 100, state(5.0));
  late.Advance(100);
  EXPECT_EQ(late.held()(0), 0.0);  // the operating point until SG 0's first sample
  EXPECT_EQ(late.held()(4), 5.0);
}

TEST(PerturbationStatistics, GaussianMomentsAndTheRiskIdentity) {
  // Gaussian samples: M3 = 0 and m4 = 2 tr((W Q)^2) (Isserlis), so Rc = 4 E[x'QWQx] - 2 tr.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  const int n = 4, samples = 400000;
  Eigen::MatrixXd l(n, n);
  l << 1.0, 0, 0, 0, 0.5, 0.8, 0, 0, -0.3, 0.2, 0.6, 0, 0.1, -0.4, 0.3, 0.5;
  Eigen::MatrixXd e(n, samples);
  for (int k = 0; k < samples; ++k) {
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z(i) = normal(rng);
    e.col(k) = l * z;
  }
  const Eigen::VectorXd q = (Eigen::VectorXd(n) << 1.0, 2.0, 0.5, 1.5).finished();
  const PerturbationStatistics s = EstimateStatistics(e, q);
  const Eigen::MatrixXd w = l * l.transpose();
  EXPECT_LE((s.w - w).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LE(s.m3.cwiseAbs().maxCoeff(), 0.05);
  const Eigen::MatrixXd wq = w * q.asDiagonal();
  EXPECT_NEAR(s.m4, 2.0 * (wq * wq).trace(), 0.03 * s.m4);
}

// A small stable closed loop driven by Gaussian noise: Rc by its definition (Monte Carlo of
// the conditional variance) equals the quadratic form of eq. (10).
TEST(PerturbationStatistics, RiskByDefinitionEqualsTheQuadraticForm) {
  const int n = 4, steps = 40000;
  Eigen::MatrixXd a(n, n), b(n, 1);
  a << 0.9, 0.2, 0.0, 0.0, -0.2, 0.9, 0.1, 0.0, 0.0, 0.0, 0.7, 0.3, 0.1, 0.0, -0.3, 0.7;
  b << 0.0, 1.0, 0.0, 0.5;
  const Eigen::MatrixXd k = (Eigen::MatrixXd(1, n) << 0.1, 0.2, 0.0, 0.1).finished();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  Disturbance d{Eigen::VectorXd::Zero(n), Eigen::MatrixXd(n, steps)};
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < n; ++i) d.noise(i, t) = 0.1 * normal(rng) * (1.0 + 0.5 * i);
  }
  const Eigen::VectorXd q = (Eigen::VectorXd(n) << 1.0, 2.0, 0.5, 1.5).finished();
  const PerturbationStatistics s = EstimateStatistics(d.noise, q);
  const RiskForm form = MakeRiskForm(s);
  WindowSpec spec{&a, &b, {q, Eigen::VectorXd::Ones(1)}, &form, steps};
  const double by_definition = RiskByDefinition(spec, k, d, s);
  const double quadratic = RiskOf(Rollout(spec, k, d), s, q, spec.steps);
  EXPECT_GT(by_definition, 0.0);
  EXPECT_NEAR(quadratic, by_definition, 0.05 * by_definition);
}

// A 3-machine training scenario for the tests, small and quick (`extra` may give its own
// sgdmax block; the default keeps a regression from running for long).
std::string SmallTraining(const std::string& name, const std::string& extra) {
  const std::string sgdmax =
      extra.find("sgdmax:") == std::string::npos ? "sgdmax: {iterations: 2, samples: 4}\n" : "";
  return test::WriteTemp(name, "design: test\ncase: " + test::Wscc9() +
                                   "\nwindow_s: 5\ndisturbance: {impulse_amplitude_pu: 0.1}\n" +
                                   sgdmax + extra);
}

struct Small {
  Case c;
  LinearizedCase lc;
  Eigen::MatrixXd pattern;
};

Small MakeSmall() {
  Small s{LoadCase(test::Wscc9()), {}, {}};
  s.lc = LinearizeCase(s.c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  s.pattern = CommunicationPattern(s.c, true);
  return s;
}

TEST(Zopg, AverageMatchesTheDirectionalDerivative) {
  const Small sm = MakeSmall();
  const TrainingScenario ts = LoadTrainingScenario(SmallTraining("zopg.yaml", ""));
  TrainingObjective objective(sm.lc.linear, 3, ts, nullptr);
  objective.BeginIteration(5, 0);
  const Eigen::MatrixXd k = ReferenceLqrGain(sm.c, sm.lc.linear.a, sm.lc.linear.b,
                                             Eigen::Vector4d::Ones(), 10.0, true, false);
  SgdmaxOptions o;
  o.radius = 1e-3;
  o.samples = 20000;
  int diverged = 0;
  const Evaluation at_k = objective.Evaluate(k);
  const Eigen::MatrixXd g = ZeroOrderGradient(
      objective, k, Eigen::MatrixXd::Ones(k.rows(), k.cols()), at_k, o, 99, &diverged);
  EXPECT_EQ(diverged, 0);
  // The whole estimate against central differences of every entry: with M = 20000 the
  // sampling error is about sqrt(n_K / M) ~ 5 % of |grad|, and r = 1e-3 makes the smoothing
  // bias negligible; a wrong n_K / r scale would be off by far more.
  Eigen::MatrixXd fd(k.rows(), k.cols());
  const double h = 1e-5;
  for (int i = 0; i < k.rows(); ++i) {
    for (int j = 0; j < k.cols(); ++j) {
      Eigen::MatrixXd plus = k, minus = k;
      plus(i, j) += h;
      minus(i, j) -= h;
      fd(i, j) =
          (objective.Evaluate(plus).lagrangian.value - objective.Evaluate(minus).lagrangian.value) /
          (2 * h);
    }
  }
  EXPECT_LE((g - fd).norm(), 0.2 * fd.norm());
}

// ZOPG approaches the exact gradient as M grows. Over a 60 s window the transient has died
// out, so the exact (infinite-horizon Lyapunov) gradient is the window cost's gradient.
TEST(Zopg, ApproachesTheExactGradientAsSamplesGrow) {
  const Small sm = MakeSmall();
  const TrainingScenario ts = LoadTrainingScenario(
      SmallTraining("zopg_m.yaml", "window_s: 60\nsgdmax: {evaluator: lyapunov, iterations: 1}\n"));
  TrainingObjective objective(sm.lc.linear, 3, ts, nullptr);
  objective.BeginIteration(1, 0);
  const Eigen::MatrixXd k = ReferenceLqrGain(sm.c, sm.lc.linear.a, sm.lc.linear.b,
                                             Eigen::Vector4d::Ones(), 10.0, true, false);
  const Eigen::MatrixXd exact = objective.ExactGradient(k, 0.0);
  const Eigen::MatrixXd full = Eigen::MatrixXd::Ones(k.rows(), k.cols());
  std::vector<double> errors;
  for (int m : {100, 1000, 10000}) {
    SgdmaxOptions o;
    o.radius = 1e-3;
    o.samples = m;
    int diverged = 0;
    const Eigen::MatrixXd g =
        ZeroOrderGradient(objective, k, full, objective.Evaluate(k), o, 7, &diverged);
    errors.push_back((g - exact).norm() / exact.norm());
  }
  // The sampling error falls like 1 / sqrt(M): by ~10x over 100x more samples.
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 0.15);
  EXPECT_LT(errors[2], 0.3 * errors[0]);
}

TEST(Sgdmax, KeepsThePatternAndResumesToTheSameGain) {
  const Small sm = MakeSmall();
  const std::string k0 = test::WriteTemp("k0.csv", "");
  WriteMatrixCsv(k0, ReferenceLqrGain(sm.c, sm.lc.linear.a, sm.lc.linear.b, Eigen::Vector4d::Ones(),
                                      10.0, true, true));
  const std::string opts = "initial_gain: " + k0 +
                           "\nsgdmax: {samples: 8, step: 1e-5, iterations: 6, "
                           "checkpoint_every: 3, threads: 2}\n";
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests";
  const TrainingOutcome full = Train(LoadTrainingScenario(SmallTraining("full.yaml", opts)),
                                     (dir / "full").string(), false, nullptr);
  // Killed after 3 iterations, then resumed.
  std::string half_opts = opts;
  half_opts.replace(half_opts.find("iterations: 6"), 13, "iterations: 3");
  Train(LoadTrainingScenario(SmallTraining("half.yaml", half_opts)), (dir / "half").string(), false,
        nullptr);
  const TrainingOutcome resumed = Train(LoadTrainingScenario(SmallTraining("full.yaml", opts)),
                                        (dir / "half").string(), true, nullptr);
  EXPECT_EQ(resumed.first_iteration, 3);
  EXPECT_TRUE((resumed.k.array() == full.k.array()).all()) << "resumed run differs";
  EXPECT_TRUE((full.k.array() != 0.0 && sm.pattern.array() == 0.0).count() == 0);
  EXPECT_GT((full.k - ReadMatrixCsv(k0)).cwiseAbs().maxCoeff(), 0.0);  // it did move
  // And the thread count does not change the result.
  std::string one_thread = opts;
  one_thread.replace(one_thread.find("threads: 2"), 10, "threads: 1");
  const TrainingOutcome serial =
      Train(LoadTrainingScenario(SmallTraining("serial.yaml", one_thread)),
            (dir / "serial").string(), false, nullptr);
  EXPECT_TRUE((serial.k.array() == full.k.array()).all());
}

// On the 68-bus case the WAMS pattern has 284 structural zeros; training keeps them.
TEST(Sgdmax, TrainingKeepsTheWamsPatternOf68Bus) {
  const Case c = LoadCase(test::Ieee68());
  const LinearizedCase lc = LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  const Eigen::MatrixXd pattern = CommunicationPattern(c, true);
  ASSERT_EQ(FreeEntries(pattern), 932);
  const std::string k0 = test::WriteTemp("k68.csv", "");
  WriteMatrixCsv(k0, ReferenceLqrGain(c, lc.linear.a, lc.linear.b, Eigen::Vector4d::Ones(), 100.0,
                                      true, true));
  const std::string path = test::WriteTemp(
      "train68.yaml", "design: test\ncase: " + test::Ieee68() + "\ninitial_gain: " + k0 +
                          "\nwindow_s: 2\nsgdmax: {samples: 4, step: 1e-3, iterations: 2}\n");
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "train68";
  const TrainingOutcome out = Train(LoadTrainingScenario(path), dir.string(), false, nullptr);
  EXPECT_EQ((out.k.array() != 0.0 && pattern.array() == 0.0).count(), 0);
  EXPECT_GT((out.k - ReadMatrixCsv(k0)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Sgdmax, AnUnstableStartIsRejected) {
  const Small sm = MakeSmall();
  const std::string k0 = test::WriteTemp("unstable.csv", "");
  WriteMatrixCsv(k0, -20.0 * sm.pattern);  // strong positive feedback
  const TrainingScenario ts =
      LoadTrainingScenario(SmallTraining("unstable.yaml", "initial_gain: " + k0 + "\n"));
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "unstable";
  try {
    Train(ts, dir.string(), false, nullptr);
    FAIL() << "an unstable start was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("initial_gain"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("unstable"));
  }
}

TEST(Lyapunov, WindowGramianIsTheSumItStandsFor) {
  Eigen::MatrixXd a(3, 3), m(3, 3);
  a << 0.9, 0.3, 0.0, -0.2, 0.8, 0.1, 0.05, 0.0, 0.7;
  m << 2.0, 0.1, 0.0, 0.1, 1.0, 0.3, 0.0, 0.3, 0.5;
  for (long steps : {1L, 2L, 7L, 100L, 2000L}) {
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(3, 3), power = Eigen::MatrixXd::Identity(3, 3);
    for (long t = 0; t < steps; ++t, power = a * power) sum += power.transpose() * m * power;
    EXPECT_LE((WindowGramian(a, m, steps) - sum).cwiseAbs().maxCoeff(), 1e-10 * sum.norm())
        << steps;
  }
}

// The exact expected window cost equals the mean of rollouts within its confidence interval.
TEST(Lyapunov, ExpectedWindowCostEqualsTheMeanOfRollouts) {
  const Small sm = MakeSmall();
  const TrainingScenario ts = LoadTrainingScenario(SmallTraining("lyap.yaml", ""));
  TrainingObjective objective(sm.lc.linear, 3, ts, nullptr);
  const Eigen::MatrixXd k = ReferenceLqrGain(sm.c, sm.lc.linear.a, sm.lc.linear.b,
                                             Eigen::Vector4d::Ones(), 10.0, true, true);
  const ExactWindowCost exact = ExpectedWindowCost(
      sm.lc.linear.a, sm.lc.linear.b, k, objective.initial_covariance(), objective.spec().weights.q,
      objective.spec().weights.r, nullptr, objective.spec().steps);
  const int n = 2000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    objective.BeginIteration(1000 + i, i);
    const double c = objective.Evaluate(k).cost.r0();
    sum += c;
    sum2 += c * c;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, exact.state_cost + exact.input_cost, 4.0 * sd / std::sqrt(n));
}

TEST(Lyapunov, ExactGradientMatchesFiniteDifferences) {
  const Small sm = MakeSmall();
  const Eigen::MatrixXd& a = sm.lc.linear.a;
  const Eigen::MatrixXd& b = sm.lc.linear.b;
  const Eigen::MatrixXd k = ReferenceLqrGain(sm.c, a, b, Eigen::Vector4d::Ones(), 10.0, true, true);
  const Eigen::MatrixXd sigma0 = 0.01 * b * b.transpose();
  const Eigen::VectorXd q = Eigen::VectorXd::Ones(12), r = Eigen::VectorXd::Ones(4);
  auto cost = [&](const Eigen::MatrixXd& kk) {
    const Eigen::MatrixXd a_k = a - b * kk;
    return (DiscreteLyapunov(a_k, Eigen::MatrixXd(q.asDiagonal()) + kk.transpose() * kk) * sigma0)
               .trace() /
           500.0;
  };
  const Eigen::MatrixXd g = ExactPolicyGradient(a, b, k, sigma0, q.asDiagonal(), r, 500);
  for (std::uint64_t seed : {4u, 5u}) {
    const Eigen::MatrixXd dir = SampleDirection(Eigen::MatrixXd::Ones(4, 12), seed);
    const double h = 1e-6;
    const double fd = (cost(k + h * dir) - cost(k - h * dir)) / (2 * h);
    EXPECT_NEAR((g.array() * dir.array()).sum(), fd, 1e-5 * g.norm()) << seed;
  }
}

// With a full pattern, no delay and lambda = 0, SGDmax with the exact gradient reaches the
// DARE optimum: the cost of its gain within 1 % of the Riccati solution's.
TEST(Sgdmax, ReachesTheRiccatiOptimumWithAFullGain) {
  const Small sm = MakeSmall();
  ASSERT_EQ(FreeEntries(sm.pattern), sm.pattern.size());  // two areas that talk: full K
  const Eigen::MatrixXd& a = sm.lc.linear.a;
  const Eigen::MatrixXd& b = sm.lc.linear.b;
  const std::string k0 = test::WriteTemp("dare_k0.csv", "");
  WriteMatrixCsv(k0, ReferenceLqrGain(sm.c, a, b, Eigen::Vector4d::Ones(), 30.0, true, false));
  const TrainingScenario ts = LoadTrainingScenario(
      SmallTraining("dare.yaml", "initial_gain: " + k0 +
                                     "\nsgdmax: {gradient: exact, evaluator: lyapunov, step: 150, "
                                     "iterations: 6000, checkpoint_every: 6000}\n"));
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "dare";
  const TrainingOutcome out = Train(ts, dir.string(), false, nullptr);
  TrainingObjective objective(sm.lc.linear, 3, ts, nullptr);
  const Eigen::VectorXd q = Eigen::VectorXd::Ones(12);
  auto infinite_cost = [&](const Eigen::MatrixXd& k) {
    return (DiscreteLyapunov(a - b * k, Eigen::MatrixXd(q.asDiagonal()) + k.transpose() * k) *
            objective.initial_covariance())
        .trace();
  };
  const Eigen::MatrixXd k_dare = LqrGain(a, b, q.asDiagonal(), Eigen::MatrixXd::Identity(4, 4));
  EXPECT_LE(infinite_cost(out.k), 1.01 * infinite_cost(k_dare));
  EXPECT_GT(infinite_cost(ReadMatrixCsv(k0)), 1.01 * infinite_cost(k_dare));  // it had to move
}

}  // namespace
}  // namespace wadc

namespace wadc {
namespace {

// The paper's formulation (risk.statistics.offline): the statistics are those of the pool
// under the start gain, taken once, and the design is judged on them; at the start gain
// they are the gain's own, so both risks agree there.
TEST(Lbfgs, OfflineStatisticsAreTheStartGainsAndFrozen) {
  const Small sm = MakeSmall();
  const std::string k0_file = test::WriteTemp("k0_offline.csv", "");
  const Eigen::MatrixXd k0 = ReferenceLqrGain(sm.c, sm.lc.linear.a, sm.lc.linear.b,
                                              Eigen::Vector4d::Ones(), 10.0, true, true);
  WriteMatrixCsv(k0_file, k0);
  const std::string risk =
      "initial_gain: " + k0_file +
      "\noptimizer: lbfgs\nrisk: {c: 1.0e-9, lambda_max: 1.0e9, statistics: {max_delay_s: "
      "0.05, runs: 4, kept_per_run: 16, offline: true}}\n";
  const TrainingScenario ts = LoadTrainingScenario(SmallTraining("offline.yaml", risk));
  ASSERT_TRUE(ts.statistics_offline);
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "offline";
  std::filesystem::remove_all(dir);
  const TrainingOutcome out = Train(ts, dir.string(), false, nullptr);

  const int ng = static_cast<int>(sm.c.generators.size());
  const GapPool pool = ScenarioGapPool(ts, sm.lc, k0);
  const PerturbationStatistics at_start = StatisticsAt(ts, sm.lc, pool, k0);
  const PerturbationStatistics saved = LoadStatistics((dir / "statistics").string());
  EXPECT_TRUE(saved.w.isApprox(at_start.w, 1e-9));
  EXPECT_NEAR(saved.m4, at_start.m4, 1e-9 * std::abs(at_start.m4));

  DesignProblem frozen = ScenarioProblem(ts, sm.lc.linear, ng, nullptr);
  frozen.statistics = &saved;
  const DesignProblem own = ScenarioProblem(ts, sm.lc.linear, ng, &pool);
  const double rc_start = ExactDesignCost(own, k0, 0.0, false, true).rc;
  EXPECT_NEAR(ExactDesignCost(frozen, k0, 0.0, false, true).rc, rc_start, 1e-9 * rc_start);
  const nlohmann::json meta = nlohmann::json::parse(std::ifstream(dir / "K.json"));
  const double rc_trained = ExactDesignCost(frozen, out.k, 0.0, false, true).rc;
  EXPECT_NEAR(meta.at("Rc_training_statistics").get<double>(), rc_trained, 1e-9 * rc_trained);
  EXPECT_LT(rc_trained, rc_start);  // the constraint pulled it down on the frozen statistics
  EXPECT_EQ(meta.at("statistics").at("follow"), "offline");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wadc
