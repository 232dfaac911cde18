// Training of a WADC design: the training scenario file, the objective of Algorithm 1 on
// the linear model, the perturbation statistics of xi', and a run with checkpoints.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/learning/design_optimizer.hpp"
#include "core/learning/gap_statistics.hpp"
#include "core/analysis/linear_model.hpp"
#include "core/control/window_cost.hpp"
#include "core/control/rollout.hpp"
#include "core/learning/sgdmax.hpp"

namespace wadc {

struct TrainingScenario {
  std::string file;
  std::string design;         // sg, sg-risk, vsc, vsc-risk, ...
  std::string case_file;
  bool with_vscs = true;      // control nodes: the SGs, plus the VSCs
  double window_s = 20.0;
  double step_s = 0.01;
  // The training disturbance: x0 from one-step impulses of N(0, amplitude^2) pu on every
  // SG's exciter input (paper V-A: "random impulse inputs applied to all generators"),
  // `initial_states` of them per iteration, plus process noise xi_t ~ N(0, noise_std^2 I).
  double impulse_amplitude_pu = 1.0;
  int initial_states = 1;
  double noise_std = 0.0;
  Eigen::Vector4d q_per_generator{1.0, 1.0, 1.0, 1.0};  // delta (rad), omega (rad/s), E, Efd
  double r_weight = 1.0;
  bool risk_constrained = false;
  double tolerance_c = 0.5;   // c
  double lambda_max = 10.0;   // Lambda
  // The statistics of xi' = xi - B beta (eq. 7), following the gain: the gaps of rollouts
  // through sampled channels (delays U[0, max_delay_s], losses) under `statistics_gain`, over
  // `statistics_runs` channel draws (core/learning/gap_statistics).
  std::string statistics_gain;  // empty: the initial gain
  double statistics_max_delay_s = 0.1;
  double statistics_loss = 0.0;
  int statistics_runs = 16;
  int statistics_kept_per_run = 64;    // importance-thinned steps kept of each draw (m4)
  int statistics_zopg_samples = 256;   // ZOPG: the pool subsample of an iteration (0: all)
  std::string statistics_dir;   // frozen statistics (mean.csv, W.csv, ...) instead, e.g. from DDS
  std::string initial_gain;     // empty: K = 0, allowed only without iterations
  SgdmaxOptions sgdmax;
  // `sgdmax` (Algorithm 1) or `lbfgs`: the converged design, L-BFGS with the exact gradient
  // (core/learning/design_optimizer), the risk's multiplier searched and the gap pool rebuilt at the
  // design until its own Rc meets c (`lbfgs.refreshes` at most).
  bool exact_design = false;
  LbfgsOptions lbfgs;
  int refreshes = 4;
  long checkpoint_every = 100;
  // `rollout` (the paper: one window per disturbance drawn) or `lyapunov` (the exact
  // expectation over x0 by doubling, beyond the paper; ignores noise_std).
  bool exact_evaluator = false;
};

TrainingScenario LoadTrainingScenario(const std::string& path);

// R = r I of the shipped designs: with R = I the LQR optimum of the 4th-order design model,
// full-information or structured, destabilizes the 6th-order test plant (docs/training-format.md).
inline constexpr double kShippedInputWeight = 100.0;

// What `wadc evaluate` judges a gain with; the defaults are the command's.
struct EvaluationSettings {
  double max_delay_s = 0.1;   // the statistics' channel: delays U[0, max], losses
  double loss = 0.0;
  int draws = TrainingScenario{}.statistics_runs;
  int kept_per_draw = TrainingScenario{}.statistics_kept_per_run;
  int seed = 1;               // of the channel draws
  double r = kShippedInputWeight;  // R = r I of R0
  double c = 0.5;             // c and Lambda of the Lagrangian
  double lambda_max = 10.0;
};
// The training scenario `wadc evaluate` evaluates a gain in: the settings', the rest the
// training defaults (the window, the training disturbance, Q).
TrainingScenario EvaluationScenario(const std::string& case_file, const EvaluationSettings& e);

// Salt of the statistics' random streams, apart from the training iterations' (seeding.hpp).
inline constexpr std::uint64_t kStatisticsSalt = 0x57a7157c5ULL;

// Disturbance realizations for one iteration (or one test), from a seed.
std::vector<Disturbance> SampleDisturbances(const LinearModel& lin, int num_generators,
                                            const TrainingScenario& s, std::uint64_t seed);

// The design model of a training scenario: its case linearized (4th-order SGs, the paper's
// exciters) at its control step.
LinearizedCase DesignModel(const TrainingScenario& s);

// The gap pool options of a scenario (the statistics' channel, draws, window, amplitude).
GapPoolOptions PoolOptions(const TrainingScenario& s);
// The gap pool of a scenario under gain k: deterministic in the scenario's seed, so that
// rollout workers rebuild the trainer's pool.
GapPool ScenarioGapPool(const TrainingScenario& s, const LinearizedCase& lc, const Eigen::MatrixXd& k);
// The gain the statistics' rollouts run under: risk.statistics.gain, else the initial gain.
Eigen::MatrixXd StatisticsReferenceGain(const TrainingScenario& s, const LinearizedCase& lc);
// The design problem of the exact optimizer for a scenario (Q, R, Sigma0, T) on `gaps`.
DesignProblem ScenarioProblem(const TrainingScenario& s, const LinearModel& lin, int num_generators,
                              const GapPool* gaps);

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

// One rollout of u = -K x~ through a channel drawn from `run_seed` (delays U[0, the
// statistics' max], their loss), from the first disturbance drawn from it; `perturbation`
// (if not null) receives xi' per step.
WindowCost ChannelRollout(const LinearModel& lin, const Case& c, const TrainingScenario& s,
                          const WindowSpec& spec, const Eigen::MatrixXd& k, std::uint64_t run_seed,
                          Eigen::MatrixXd* perturbation = nullptr);

// Estimates the statistics of xi' from rollouts through sampled channels under gain k.
PerturbationStatistics EstimatePerturbation(const LinearModel& lin, const Case& c,
                                            const TrainingScenario& s, const Eigen::MatrixXd& k,
                                            std::uint64_t seed);

// FNV-1a 64 (hex) of the files' bytes in turn: identifies a case (a gain's K.json) or a
// training scenario with its case (trainer and rollout workers must load the same).
std::string FileFnv1a64(const std::vector<std::string>& paths);

// xi'_t = x_{t+1} - (A - B K) x_t along a trajectory of the linear plant (`states`: a
// column per step, x_0 first), for t = first ... T-2: what the channel did to the delay-free
// closed loop (eq. 7).
Eigen::MatrixXd PerturbationSamples(const LinearModel& lin, const Eigen::MatrixXd& k,
                                    const Eigen::MatrixXd& states, int first);
// The statistics of xi' from the samples of several runs, with the scenario's Q.
PerturbationStatistics StatisticsOfRuns(const TrainingScenario& s, int num_generators,
                                        const std::vector<Eigen::MatrixXd>& runs);

void SaveStatistics(const std::string& dir, const PerturbationStatistics& s);
PerturbationStatistics LoadStatistics(const std::string& dir);

// Progress of a run, once per iteration.
// total: the iterations planned, or 0 when unknown (L-BFGS: a record per 50 evaluations, its
// seconds the time since the training began).
using ProgressFn = std::function<void(const IterationRecord&, long total)>;

struct TrainingOutcome {
  Eigen::MatrixXd k;
  std::vector<IterationRecord> curve;  // this process's iterations
  double wall_s = 0.0;
  long first_iteration = 0;            // > 0 when resumed
};

// Where the M evaluations of each iteration run: in this process (empty), or through an
// objective built around the local one that spreads them over rollout workers.
using DistributeFn = std::function<std::unique_ptr<Objective>(
    Objective& local, const PerturbationStatistics& statistics)>;

// Trains into `run_dir`: curve.csv (per iteration L, R0, Rc, lambda, |G|), checkpoints
// (checkpoint.csv + checkpoint.json every checkpoint_every iterations), statistics/, and at
// the end K.csv with K.json. With `resume`, continues from the last checkpoint and ends
// with the same K as an uninterrupted run.
TrainingOutcome Train(const TrainingScenario& s, const std::string& run_dir, bool resume,
                      const ProgressFn& progress, const DistributeFn& distribute = {});

}  // namespace wadc
