#include "core/learning/gain_evaluation.hpp"

#include <cmath>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/small_signal.hpp"
#include "core/control/structured_gain.hpp"
#include "core/learning/channel_statistics.hpp"
#include "core/learning/exact_design.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/learning/statistics_file.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "core/parallel.hpp"

namespace wadc {

TrainingScenario EvaluationScenario(const std::string& case_file, const EvaluationSettings& e) {
  TrainingScenario s;
  s.case_file = case_file;
  s.statistics_max_delay_s = e.max_delay_s;
  s.statistics_loss = e.loss;
  s.statistics_runs = e.draws;
  s.statistics_kept_per_run = e.kept_per_draw;
  s.r_weight = e.r;
  s.risk_constrained = true;  // L = R0 + lambda (Rc - c) with the max-oracle's lambda
  s.tolerance_c = e.c;
  s.lambda_max = e.lambda_max;
  s.sgdmax.seed = static_cast<std::uint64_t>(e.seed);
  return s;
}

GainEvaluation EvaluateGain(const std::string& case_path, const std::string& gain_path,
                            const EvaluationSettings& e) {
  const TrainingScenario s = EvaluationScenario(case_path, e);
  const LinearizedCase lc = DesignModel(s);
  const int ng = static_cast<int>(lc.grid.generators.size());
  const int nv = static_cast<int>(lc.grid.vscs.size());
  const Eigen::MatrixXd k = LoadGain(gain_path, ng, nv);
  const Eigen::MatrixXd pattern = CommunicationPattern(lc.grid, k.rows() > ng);
  GainEvaluation out;
  out.rows = k.rows();
  out.structured = !(k.array() != 0.0 && pattern.array() == 0.0).any();
  // The gain's own statistics: the gaps of its closed loop through sampled channels (the
  // pool a training with the same seed builds), or frozen ones from a training run.
  const bool frozen = !e.statistics_dir.empty();
  const bool own_pool = !frozen && !k.isZero();
  const PerturbationStatistics frozen_stats =
      frozen ? LoadStatistics(e.statistics_dir) : PerturbationStatistics{};
  const GapPool pool = own_pool ? ScenarioGapPool(s, lc, k) : GapPool{};
  TrainingObjective objective(lc.linear, ng, s, frozen ? &frozen_stats : nullptr,
                              own_pool ? &pool : nullptr);
  const Evaluation expected = objective.EvaluateExpected(k);
  out.r0 = expected.cost.r0();
  out.rc = own_pool ? RiskWithError(ScenarioProblem(s, lc.linear, ng, nullptr), pool, k)
                    : Estimate{expected.risk, 0.0};
  std::vector<double> r0_runs(e.runs), state_runs(e.runs);
  ParallelFor(e.runs, 0, [&](int n) {
    const std::uint64_t run_seed = IterationSeed(static_cast<std::uint64_t>(e.seed), n);
    const WindowCost wc = ChannelRollout(lc.linear, lc.grid, s, objective.spec(), k, run_seed);
    r0_runs[n] = wc.r0();
    state_runs[n] = wc.state_cost;
  });
  out.r0_through_channel = MeanOf(r0_runs);
  out.state_cost_through_channel = MeanOf(state_runs);
  out.early_steps = static_cast<int>(std::lround(e.max_delay_s / s.step_s)) + 1;
  if (own_pool) {
    out.origin = OriginOfRisk(pool, k, lc.linear.b.leftCols(k.rows()),
                              s.q_per_generator.replicate(ng, 1), out.early_steps);
  }
  out.lagrangian = MaxOracle(expected.cost, out.rc.mean, e.c, e.lambda_max);
  const ClosedLoop closed = CloseLoop(lc.linear, k, Eigen::MatrixXd::Identity(4 * ng, 4 * ng));
  out.modes = ModesInBand(AnalyzeDiscreteModes(closed.a, lc.linear.dt_s, *lc.model), 0.1, 2.0);
  return out;
}

}  // namespace wadc
