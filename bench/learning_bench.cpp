// Benchmarks of the learning core on the IEEE 68-bus case (the VSC design, 19 x 64 gain):
//  - cost evaluations per second by rollout (a 20 s window, 2000 steps) and by the exact
//    Lyapunov window cost (doubling);
//  - one SGDmax iteration with ZOPG (M = 100, all cores; the rollout kernel /1 against the
//    rollouts before it /0; without and with the paper's per-gain risk) and with the exact
//    gradient; a paper-faithful design is J = 15000 of them (targets: 15 min with ZOPG, 1 min
//    exact);
//  - one evaluation of the converged designs' L-BFGS (L and its exact gradient with the
//    statistics following the gain) on the gap pools of VSC-Risk and VSC-Risk-PL (per link
//    losses: one pool per control node).
// Run: build/bench/wadc_learning_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>

#include "core/control/structured_gain.hpp"
#include "core/io/matrix_io.hpp"
#include "core/learning/exact_design.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "core/learning/training_scenario.hpp"
#include "tests/vsc68_case.hpp"

namespace wadc {
namespace {

using test::Case68;
using test::Vsc68;

TrainingScenario Scenario(bool exact) {
  TrainingScenario s;
  s.impulse_amplitude_pu = 1.0;
  s.exact_evaluator = exact;
  s.sgdmax.exact_gradient = exact;
  s.sgdmax.step = exact ? 1e-3 : 1e-4;
  return s;
}

void BM_EvaluateByRollout(benchmark::State& state) {
  const Vsc68& v = Case68();
  TrainingObjective objective(v.lc.linear, 16, Scenario(false), nullptr);
  objective.BeginIteration(1, 0);
  for (auto _ : state) benchmark::DoNotOptimize(objective.Evaluate(v.k).cost.state_cost);
  state.counters["evaluations_per_s"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_EvaluateByRollout)->Unit(benchmark::kMillisecond);

void BM_EvaluateByLyapunov(benchmark::State& state) {
  const Vsc68& v = Case68();
  TrainingObjective objective(v.lc.linear, 16, Scenario(true), nullptr);
  for (auto _ : state) benchmark::DoNotOptimize(objective.Evaluate(v.k).cost.state_cost);
  state.counters["evaluations_per_s"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_EvaluateByLyapunov)->Unit(benchmark::kMillisecond);

void Run(benchmark::State& state, Objective& objective, Eigen::MatrixXd k,
         const Eigen::MatrixXd& pattern, const SgdmaxOptions& o) {
  long j = 0;
  for (auto _ : state) benchmark::DoNotOptimize(SgdmaxIteration(objective, k, pattern, o, j++));
}

// /0: the rollouts before the kernel (Eigen's recursion), /1: the kernel's; one run measures
// both.
TrainingObjective::Rollouts RolloutsOf(const benchmark::State& state) {
  return state.range(0) == 0 ? TrainingObjective::Rollouts::kEigen
                             : TrainingObjective::Rollouts::kKernel;
}

// ZOPG's iterations.
void BM_SgdmaxIterationZopg(benchmark::State& state) {
  const Vsc68& v = Case68();
  const TrainingScenario s = Scenario(false);
  TrainingObjective objective(v.lc.linear, 16, s, nullptr);
  objective.set_rollouts(RolloutsOf(state));
  Run(state, objective, v.k, v.pattern, s.sgdmax);
}
BENCHMARK(BM_SgdmaxIterationZopg)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// The same for the paper's VSC-Risk training: each gain's risk term from its own statistics
// on the gap pool (PerturbationAt and the stationary risk per gain besides the rollouts).
void BM_SgdmaxIterationZopgRisk(benchmark::State& state) {
  const TrainingScenario s =
      LoadTrainingScenario(std::string(WADC_SOURCE_DIR) + "/scenarios/train/paper/vsc-risk.yaml");
  static const LinearizedCase lc = DesignModel(s);
  static const GapPool pool = ScenarioGapPool(s, lc, StatisticsReferenceGain(s, lc));
  TrainingObjective objective(lc.linear, 16, s, nullptr, &pool);
  objective.set_rollouts(RolloutsOf(state));
  Run(state, objective, StatisticsReferenceGain(s, lc), CommunicationPattern(lc.grid, true),
      s.sgdmax);
}
BENCHMARK(BM_SgdmaxIterationZopgRisk)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void BM_SgdmaxIterationExact(benchmark::State& state) {
  const Vsc68& v = Case68();
  const TrainingScenario s = Scenario(true);
  TrainingObjective objective(v.lc.linear, 16, s, nullptr);
  Run(state, objective, v.k, v.pattern, s.sgdmax);
}
BENCHMARK(BM_SgdmaxIterationExact)->Unit(benchmark::kMillisecond)->UseRealTime();

// A shipped risk design's scenario with its pool built at the shipped gain.
struct RiskDesign68 {
  explicit RiskDesign68(const std::string& design)
      : s(LoadTrainingScenario(std::string(WADC_SOURCE_DIR) + "/scenarios/train/" + design +
                               ".yaml")),
        lc(DesignModel(s)),
        k(ReadMatrixCsv(std::string(WADC_SOURCE_DIR) + "/scenarios/gains/" +
                        std::filesystem::path(design).filename().string() + ".csv")),
        pool(ScenarioGapPool(s, lc, k)) {}
  TrainingScenario s;
  LinearizedCase lc;
  Eigen::MatrixXd k;
  GapPool pool;
};

void EvaluateDesign(benchmark::State& state, const std::string& design) {
  static std::map<std::string, std::unique_ptr<RiskDesign68>> cache;
  auto& d = cache[design];
  if (!d) d = std::make_unique<RiskDesign68>(design);
  const DesignProblem p =
      ScenarioProblem(d->s, d->lc.linear, static_cast<int>(d->lc.grid.generators.size()), &d->pool);
  for (auto _ : state)
    benchmark::DoNotOptimize(ExactDesignCost(p, d->k, 700.0, true, false).gradient);
  state.counters["evaluations_per_s"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DesignEvaluationVscRisk(benchmark::State& state) { EvaluateDesign(state, "vsc-risk"); }
BENCHMARK(BM_DesignEvaluationVscRisk)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DesignEvaluationVscRiskPl(benchmark::State& state) {
  EvaluateDesign(state, "extra/vsc-risk-pl");
}
BENCHMARK(BM_DesignEvaluationVscRiskPl)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace wadc

BENCHMARK_MAIN();
