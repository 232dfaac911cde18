// The objective of Algorithm 1 on a training scenario's linear model.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/control/rollout.hpp"
#include "core/control/window_cost.hpp"
#include "core/learning/gap_statistics.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc {

// The objective of Algorithm 1 on the linear model: window costs without delay, the risk
// through its quadratic form (eq. 10), the Lagrangian with the max-oracle (eq. 11). The risk's
// statistics follow the gain through `gaps`, or are `frozen` (given, e.g. over DDS).
class TrainingObjective final : public Objective {
 public:
  TrainingObjective(const LinearModel& lin, int num_generators, const TrainingScenario& s,
                    const PerturbationStatistics* frozen, const GapPool* gaps = nullptr);
  void BeginIteration(std::uint64_t seed, long iteration) override;
  Evaluation Evaluate(const Eigen::MatrixXd& k) const override;
  Evaluation EvaluateExpected(const Eigen::MatrixXd& k) const override;
  bool Admissible(const Eigen::MatrixXd& k) const override;
  Eigen::MatrixXd ExactGradient(const Eigen::MatrixXd& k, double lambda) const override;
  const WindowSpec& spec() const { return spec_; }
  // How Evaluate rolls the closed loops out: by RolloutBatch's kernel, or by Rollout, the
  // matrix-vector recursion in Eigen with W's factor from W, as before the kernel: the
  // reference the tests and the benchmark compare with (the same costs to round-off).
  enum class Rollouts { kKernel, kEigen };
  void set_rollouts(Rollouts r) { rollouts_ = r; }
  // E[x0 x0'] of the training disturbance: amplitude^2 B_V B_V'.
  const Eigen::MatrixXd& initial_covariance() const { return sigma0_; }

 private:
  const LinearModel& lin_;
  int num_generators_;
  TrainingScenario scenario_;
  const PerturbationStatistics* statistics_;
  const GapPool* gaps_;
  GapPool iteration_gaps_;  // ZOPG's common subsample of the pool for this iteration
  RiskForm risk_form_;
  Rollouts rollouts_ = Rollouts::kKernel;
  // A gain's risk term: on the gap pool its own form and the stationary part, `unbounded`
  // where A - B K is unstable (the perturbation's risk has no bound).
  struct GainRisk {
    RiskForm form;
    double stationary = 0.0;
    bool unbounded = false;
  };
  bool RiskFollowsGain() const;
  GainRisk RiskOfGain(const Eigen::MatrixXd& k) const;
  // The window costs of u = -K x from each disturbance of the iteration (those after one
  // that diverged may be missing), carrying `form` (null: no risk term).
  std::vector<WindowCost> RollOut(const Eigen::MatrixXd& k, const RiskForm* form) const;
  // Adds Rc (when the cost carries the risk term) and the max-oracle's lambda and L;
  // `stationary` is the perturbation-driven part of a gap-pool risk.
  Evaluation Complete(const WindowCost& cost, bool with_risk, double stationary = 0.0) const;
  WindowSpec spec_;
  Eigen::MatrixXd sigma0_;
  std::vector<Disturbance> disturbances_;
};

}  // namespace wadc
