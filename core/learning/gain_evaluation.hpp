// What `wadc evaluate` computes of a gain: R0 in expectation, Rc with its standard error and
// where it comes from, the Lagrangian, the costs through sampled channels, and the
// closed-loop modes; the command only prints them.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/analysis/mode.hpp"
#include "core/control/window_cost.hpp"
#include "core/learning/gap_statistics.hpp"
#include "core/learning/training_scenario.hpp"
#include "core/mean_estimate.hpp"

namespace wadc {

// What `wadc evaluate` judges a gain with; the defaults are the command's.
struct EvaluationSettings {
  double max_delay_s = 0.1;  // the statistics' channel: delays U[0, max], losses
  double loss = 0.0;
  int draws = TrainingScenario{}.statistics_runs;
  int kept_per_draw = TrainingScenario{}.statistics_kept_per_run;
  int seed = 1;                    // of the channel draws
  double r = kShippedInputWeight;  // R = r I of R0
  double c = 0.5;                  // c and Lambda of the Lagrangian
  double lambda_max = 10.0;
  int runs = 100;              // rollouts through sampled channels averaged
  std::string statistics_dir;  // frozen statistics (a training run's statistics/); empty: own
};
// The training scenario `wadc evaluate` evaluates a gain in: the settings', the rest the
// training defaults (the window, the training disturbance, Q).
TrainingScenario EvaluationScenario(const std::string& case_file, const EvaluationSettings& e);

struct GainEvaluation {
  long rows = 0;            // control inputs of K
  bool structured = false;  // nonzero only where the case's WAMS pattern allows
  double r0 = 0.0;          // expected over x0 on the design model, no delay
  // The risk with the gain's own statistics (the gap pool a training with the same seed
  // builds), or frozen ones; its standard error 0 with frozen statistics or K = 0.
  Estimate rc;
  Lagrangian lagrangian;  // L = R0 + lambda (Rc - c), the max-oracle's lambda
  // Where Rc comes from (zero with frozen statistics or K = 0): the share of E[(e'Qe)^2] in
  // the first `early_steps` steps after the impulse (those within the largest delay).
  RiskOrigin origin;
  int early_steps = 0;
  // The mean costs of `runs` rollouts through sampled channels, each its own disturbance.
  Estimate r0_through_channel, state_cost_through_channel;
  std::vector<Mode> modes;  // of A - B K in 0.1-2 Hz
};

// Evaluates the gain in `gain_path` on the case in `case_path`.
GainEvaluation EvaluateGain(const std::string& case_path, const std::string& gain_path,
                            const EvaluationSettings& e);

}  // namespace wadc
