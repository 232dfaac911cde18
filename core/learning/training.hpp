// Training of a WADC design from its training scenario (core/learning/training_scenario.hpp)
// into a run folder: SGDmax with checkpoints (core/learning/sgdmax_training.hpp) or the
// converged design (core/learning/exact_training.hpp).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/control/window_cost.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc {

// Progress of a run, once per iteration.
// total: the iterations planned, or 0 when unknown (L-BFGS: a record per 50 evaluations, its
// seconds the time since the training began).
using ProgressFn = std::function<void(const IterationRecord&, long total)>;

struct TrainingOutcome {
  Eigen::MatrixXd k;
  std::vector<IterationRecord> curve;  // this process's iterations
  double wall_s = 0.0;
  long first_iteration = 0;  // > 0 when resumed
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
