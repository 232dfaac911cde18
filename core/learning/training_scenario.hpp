// The training scenario file (docs/training-format.md): a design's case, window, training
// disturbance, weights, risk constraint and its statistics' channel, and the optimizer's
// settings, as plain data.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "core/control_step.hpp"
#include "core/learning/design_optimizer.hpp"
#include "core/learning/sgdmax.hpp"

namespace wadc {

struct TrainingScenario {
  std::string file;
  std::string design;  // sg, sg-risk, vsc, vsc-risk, ...
  std::string case_file;
  bool with_vscs = true;  // control nodes: the SGs, plus the VSCs
  double window_s = 20.0;
  double step_s = kControlStepS;
  // The training disturbance: x0 from one-step impulses of N(0, amplitude^2) pu on every
  // SG's exciter input (paper V-A: "random impulse inputs applied to all generators"),
  // `initial_states` of them per iteration, plus process noise xi_t ~ N(0, noise_std^2 I).
  double impulse_amplitude_pu = 1.0;
  int initial_states = 1;
  double noise_std = 0.0;
  Eigen::Vector4d q_per_generator{1.0, 1.0, 1.0, 1.0};  // delta (rad), omega (rad/s), E, Efd
  double r_weight = 1.0;
  bool risk_constrained = false;
  double tolerance_c = 0.5;  // c
  double lambda_max = 10.0;  // Lambda
  // The statistics of xi' = xi - B beta (eq. 7), following the gain: the gaps of rollouts
  // through sampled channels (delays U[0, max_delay_s], losses) under `statistics_gain`, over
  // `statistics_runs` channel draws (core/learning/gap_statistics).
  std::string statistics_gain;  // empty: the initial gain
  double statistics_max_delay_s = 0.1;
  double statistics_loss = 0.0;
  int statistics_runs = 16;
  int statistics_kept_per_run = 64;   // importance-thinned steps kept of each draw (m4)
  int statistics_zopg_samples = 256;  // ZOPG: the pool subsample of an iteration (0: all)
  // The paper's offline statistics (Section III): W, M3 and m4 taken once from the pool at
  // `statistics_gain` and frozen for the whole training, instead of following the gain.
  bool statistics_offline = false;
  std::string statistics_dir;  // frozen statistics (mean.csv, W.csv, ...) instead, e.g. from DDS
  std::string initial_gain;    // empty: K = 0, allowed only without iterations
  SgdmaxOptions sgdmax;
  // `sgdmax` (Algorithm 1) or `lbfgs`: the converged design, L-BFGS with the exact gradient
  // (core/learning/design_optimizer), the risk's multiplier searched and the gap pool rebuilt
  // at the design until its own Rc meets c (`lbfgs.refreshes` at most).
  bool exact_design = false;
  LbfgsOptions lbfgs;
  int refreshes = 4;
  long checkpoint_every = 100;
  // `rollout` (the paper: one window per disturbance drawn) or `lyapunov` (the exact
  // expectation over x0 by doubling, beyond the paper; ignores noise_std).
  bool exact_evaluator = false;
};

// Reads and checks a training scenario (InputError naming the file and field); the case
// and gain paths it names are taken beside it.
TrainingScenario LoadTrainingScenario(const std::string& path);

// R = r I of the shipped designs: with R = I the LQR optimum of the 4th-order design model,
// full-information or structured, destabilizes the 6th-order test plant (docs/training-format.md).
inline constexpr double kShippedInputWeight = 100.0;

}  // namespace wadc
