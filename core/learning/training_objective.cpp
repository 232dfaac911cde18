#include "core/learning/training_objective.hpp"

#include <cmath>

#include "core/analysis/lyapunov.hpp"
#include "core/error.hpp"
#include "core/learning/exact_design.hpp"
#include "core/learning/training_problem.hpp"
#include "core/seeding.hpp"

namespace wadc {

TrainingObjective::TrainingObjective(const LinearModel& lin, int num_generators,
                                     const TrainingScenario& s,
                                     const PerturbationStatistics* frozen, const GapPool* gaps)
    : lin_(lin),
      num_generators_(num_generators),
      scenario_(s),
      statistics_(gaps != nullptr ? nullptr : frozen),
      gaps_(gaps) {
  spec_.a = &lin_.a;
  spec_.b = &lin_.b;
  spec_.weights.q = s.q_per_generator.replicate(num_generators, 1);
  spec_.weights.r = Eigen::VectorXd::Constant(lin.b.cols(), s.r_weight);
  spec_.steps = static_cast<int>(std::lround(s.window_s / s.step_s));
  const Eigen::MatrixXd b_v = lin.b.leftCols(num_generators);
  sigma0_ = s.impulse_amplitude_pu * s.impulse_amplitude_pu * b_v * b_v.transpose();
  if (statistics_ != nullptr && s.risk_constrained) {  // rollouts carry the risk term only
    risk_form_ = MakeRiskForm(*statistics_);           // where it enters the objective
    spec_.risk = &risk_form_;
  }
}

void TrainingObjective::BeginIteration(std::uint64_t seed, long) {
  disturbances_ = SampleDisturbances(lin_, num_generators_, scenario_, seed);
  if (gaps_ != nullptr && scenario_.risk_constrained) {
    iteration_gaps_ = Subsample(*gaps_, scenario_.statistics_zopg_samples, DeriveSeed(seed, 3));
  }
}

namespace {

WindowCost ExactCost(const LinearModel& lin, const Eigen::MatrixXd& k,
                     const Eigen::MatrixXd& sigma0, const WindowSpec& spec,
                     const PerturbationStatistics* statistics) {
  const ExactWindowCost c =
      ExpectedWindowCost(lin.a, lin.b, k, sigma0, spec.weights.q, spec.weights.r,
                         statistics != nullptr ? &statistics->w : nullptr, spec.steps);
  if (!std::isfinite(c.state_cost + c.input_cost + c.risk_form) ||
      c.state_cost > kDivergenceBound * kDivergenceBound) {
    return {kInfiniteCost, kInfiniteCost, kInfiniteCost, true};
  }
  return {c.state_cost, c.input_cost, c.risk_form, false};
}

}  // namespace

Evaluation TrainingObjective::Complete(const WindowCost& cost, bool with_risk,
                                       double stationary) const {
  Evaluation e;
  e.cost = cost;
  if (gaps_ != nullptr && with_risk) {
    const double t = static_cast<double>(spec_.steps);
    e.risk = cost.diverged ? kInfiniteCost : cost.risk_form + (t - 1.0) / t * stationary;
  } else {
    e.risk = with_risk ? RiskOf(e.cost, *statistics_, spec_.weights.q, spec_.steps) : 0.0;
  }
  e.lagrangian = scenario_.risk_constrained
                     ? MaxOracle(e.cost, e.risk, scenario_.tolerance_c, scenario_.lambda_max)
                     : Lagrangian{e.cost.diverged ? kInfiniteCost : e.cost.r0(), 0.0};
  return e;
}

Evaluation TrainingObjective::EvaluateExpected(const Eigen::MatrixXd& k) const {
  if (gaps_ == nullptr) {
    return Complete(ExactCost(lin_, k, sigma0_, spec_, statistics_), statistics_ != nullptr);
  }
  const DesignProblem problem = ScenarioProblem(scenario_, lin_, num_generators_, gaps_);
  const DesignCost d = ExactDesignCost(problem, k, 0.0, false, true);
  WindowCost c{d.state_cost, d.input_cost, d.rc, !d.stable};
  Evaluation e = Complete(c, true);
  e.risk = d.rc;  // the window-exact risk, stationary part included
  if (!scenario_.risk_constrained)
    e.lagrangian = {d.stable ? d.r0 : kInfiniteCost, 0.0};
  else
    e.lagrangian = MaxOracle(c, d.rc, scenario_.tolerance_c, scenario_.lambda_max);
  return e;
}

bool TrainingObjective::RiskFollowsGain() const {
  return gaps_ != nullptr && scenario_.risk_constrained;
}

TrainingObjective::GainRisk TrainingObjective::RiskOfGain(const Eigen::MatrixXd& k) const {
  GainRisk r;
  if (!RiskFollowsGain()) return r;
  // With the gap pool the risk term's W is K's own: its factor and stationary part per gain.
  const Eigen::MatrixXd b_k = lin_.b.leftCols(k.rows());
  const GainPerturbation p = PerturbationAt(iteration_gaps_, k, b_k, spec_.weights.q);
  try {
    r.stationary = StationaryRisk(lin_.a - b_k * k, p.stats, spec_.weights.q);
  } catch (const SolverError&) {  // an unstable loop: the perturbation's risk is unbounded
    r.unbounded = true;
    return r;
  }
  // W = B_K cov_y B_K': its factor from cov_y (inputs x inputs) rather than from W itself.
  r.form = rollouts_ == Rollouts::kKernel ? InputRiskForm(b_k, p.cov_y) : MakeRiskForm(p.stats);
  return r;
}

std::vector<WindowCost> TrainingObjective::RollOut(const Eigen::MatrixXd& k,
                                                   const RiskForm* form) const {
  if (rollouts_ == Rollouts::kKernel) {
    std::vector<LoopSample> samples;
    for (const Disturbance& d : disturbances_) samples.push_back({&k, form, &d});
    return RolloutBatch(spec_, samples, 1);
  }
  WindowSpec spec = spec_;
  spec.risk = form;
  std::vector<WindowCost> costs;
  for (const Disturbance& d : disturbances_) {
    costs.push_back(Rollout(spec, k, d));
    if (costs.back().diverged) break;
  }
  return costs;
}

Evaluation TrainingObjective::Evaluate(const Eigen::MatrixXd& k) const {
  if (scenario_.exact_evaluator) return EvaluateExpected(k);
  const GainRisk r = RiskOfGain(k);
  if (r.unbounded) return Complete({kInfiniteCost, kInfiniteCost, kInfiniteCost, true}, true);
  const RiskForm* form = RiskFollowsGain() ? &r.form : spec_.risk;
  WindowCost total;
  const double n = static_cast<double>(disturbances_.size());
  for (const WindowCost& c : RollOut(k, form)) {
    if (c.diverged) return Complete(c, form != nullptr, r.stationary);
    total.state_cost += c.state_cost / n;
    total.input_cost += c.input_cost / n;
    total.risk_form += c.risk_form / n;
  }
  return Complete(total, form != nullptr, r.stationary);
}

bool TrainingObjective::Admissible(const Eigen::MatrixXd& k) const {
  if (!std::isfinite(Evaluate(k).lagrangian.value)) return false;
  if (!scenario_.sgdmax.exact_gradient) return true;
  const Eigen::MatrixXd a_k = lin_.a - lin_.b.leftCols(k.rows()) * k;
  return Eigen::EigenSolver<Eigen::MatrixXd>(a_k, false).eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

Eigen::MatrixXd TrainingObjective::ExactGradient(const Eigen::MatrixXd& k, double lambda) const {
  if (gaps_ != nullptr) {
    const DesignProblem problem = ScenarioProblem(scenario_, lin_, num_generators_, gaps_);
    return ExactDesignCost(problem, k, lambda, true, false).gradient;
  }
  Eigen::MatrixXd q_lambda = spec_.weights.q.asDiagonal();
  if (statistics_ != nullptr && lambda > 0.0) {
    q_lambda +=
        4.0 * lambda * spec_.weights.q.asDiagonal() * statistics_->w * spec_.weights.q.asDiagonal();
  }
  return ExactPolicyGradient(lin_.a, lin_.b, k, sigma0_, q_lambda, spec_.weights.r, spec_.steps);
}

}  // namespace wadc
