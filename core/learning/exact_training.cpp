#include "core/learning/exact_training.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"
#include "core/io/matrix_io.hpp"
#include "core/learning/design_metadata.hpp"
#include "core/learning/design_optimizer.hpp"
#include "core/learning/exact_design.hpp"
#include "core/learning/statistics_file.hpp"
#include "core/learning/training_problem.hpp"
#include "core/stopwatch.hpp"

namespace wadc {

TrainingOutcome TrainExact(const TrainingScenario& s, const LinearizedCase& lc,
                           const Eigen::MatrixXd& pattern, const std::filesystem::path& dir,
                           Eigen::MatrixXd k, std::unique_ptr<GapPool> gaps,
                           const PerturbationStatistics* frozen, const ProgressFn& progress,
                           std::chrono::steady_clock::time_point t0) {
  const int ng = static_cast<int>(lc.grid.generators.size());
  // Both tables appear whole when the design is done (a killed run has none of its own).
  AtomicFile curve_file((dir / "curve.csv").string());
  std::ostream& curve = curve_file.stream();
  curve << "evaluation,refresh,lambda,L,R0,state_cost,Rc,gradient_norm,seconds\n";
  curve.precision(10);
  AtomicFile refreshes_file((dir / "refreshes.csv").string());
  std::ostream& refreshes = refreshes_file.stream();
  refreshes << "refresh,lambda,R0,Rc_trained,Rc_own,start_gradient_norm,gradient_norm,iterations\n";
  refreshes.precision(10);
  long count = 0;
  int refresh = 0;
  const DesignProgress report = [&](const DesignIterate& it) {
    curve << it.iteration << ',' << refresh << ',' << it.lambda << ','
          << it.cost.r0 + it.lambda * it.cost.rc << ',' << it.cost.r0 << ',' << it.cost.state_cost
          << ',' << it.cost.rc << ',' << it.gradient_norm << ',' << it.seconds << '\n';
    // A line per 50 evaluations: their count is not known ahead.
    if (progress && it.iteration % 50 == 0) {
      IterationRecord rec;
      rec.iteration = it.iteration;
      rec.seconds = SecondsSince(t0);
      rec.at_k.cost = {it.cost.state_cost, it.cost.input_cost, 0.0, false};
      rec.at_k.risk = it.cost.rc;
      rec.at_k.lagrangian = {it.cost.r0 + it.lambda * it.cost.rc, it.lambda};
      rec.gradient_norm = it.gradient_norm;
      progress(rec, 0);
    }
  };
  RiskSearchOptions search;
  search.c = s.tolerance_c;
  nlohmann::json meta_refreshes = nlohmann::json::array();
  MinimizeResult result;
  double lambda = 0.0, rc_own = 0.0;
  // Every solve to the same accuracy: relative to R0's gradient at the design's start K0.
  LbfgsOptions lbfgs = s.lbfgs;
  lbfgs.reference_gradient =
      ExactDesignCost(ScenarioProblem(s, lc.linear, ng, nullptr), k, 0.0, true, false)
          .gradient.cwiseProduct(pattern)
          .norm();
  double rc_trained = 0.0;
  for (refresh = 0; refresh < s.refreshes; ++refresh) {
    DesignProblem problem = ScenarioProblem(s, lc.linear, ng, gaps.get());
    problem.statistics = frozen;
    if (s.risk_constrained) {
      search.lambda_start = lambda;  // a rebuilt pool moves the multiplier, not to 0
      const RiskDesign d = SolveRiskConstrained(problem, k, pattern, search, lbfgs, &count, report);
      result = d.result;
      lambda = d.lambda;
    } else {
      result = MinimizeLagrangian(problem, k, pattern, 0.0, lbfgs, &count, report);
    }
    k = result.k;
    rc_trained = ExactDesignCost(problem, k, 0.0, false, true).rc;
    auto own = std::make_unique<GapPool>(ScenarioGapPool(s, lc, k));
    rc_own = ExactDesignCost(ScenarioProblem(s, lc.linear, ng, own.get()), k, 0.0, false, true).rc;
    refreshes << refresh << ',' << lambda << ',' << result.cost.r0 << ',' << rc_trained << ','
              << rc_own << ',' << result.start_gradient_norm << ',' << result.gradient_norm << ','
              << result.iterations << '\n';
    gaps = std::move(own);
    if (frozen != nullptr || !s.risk_constrained) break;  // nothing follows the gain
    if (rc_own <= s.tolerance_c && std::abs(rc_own - rc_trained) <= 0.05 * rc_own) break;
  }
  TrainingOutcome out;
  out.k = k;
  out.wall_s = SecondsSince(t0);
  curve_file.Commit();
  refreshes_file.Commit();
  WriteMatrixCsv((dir / "K.csv").string(), k);
  // Frozen statistics are in statistics/ already (Train wrote them); else the design's own.
  if (frozen == nullptr)
    SaveStatistics((dir / "statistics").string(), StatisticsAt(s, lc, *gaps, k));
  nlohmann::json meta = DesignMetadata(s, pattern, out.wall_s, 0);
  meta["optimizer"] = "lbfgs";
  meta["relative_gradient"] = s.lbfgs.relative_gradient;
  meta["lambda"] = lambda;
  meta["Rc_own_statistics"] = rc_own;
  meta["Rc_training_statistics"] = rc_trained;
  // Frozen statistics keep a part of Rc no gain moves: a c below it is out of reach.
  meta["meets_c"] = !s.risk_constrained || rc_trained <= s.tolerance_c;
  meta["refreshes"] = std::min(refresh + 1, s.refreshes);
  meta["evaluations"] = count;
  meta["start_gradient_norm"] = lbfgs.reference_gradient;  // of R0 at K0
  meta["gradient_norm"] = result.gradient_norm;
  WriteFileAtomically((dir / "K.json").string(), meta.dump(2) + "\n");
  return out;
}

}  // namespace wadc
