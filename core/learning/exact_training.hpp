// The converged design of a training scenario (optimizer: lbfgs), one of Train's two drivers
// (core/learning/training.hpp).
#pragma once

#include <Eigen/Dense>
#include <chrono>
#include <filesystem>
#include <memory>

#include "core/analysis/linear_model.hpp"
#include "core/learning/gap_statistics.hpp"
#include "core/learning/training.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc {

// L-BFGS with the exact gradient from k. With `gaps`, the pool of the reference gain, the
// statistics follow the gain: a risk design searches its multiplier and rebuilds the pool at
// the design it found until its own Rc meets c and agrees with the one it was trained on
// (5 %). With `frozen` statistics instead (the paper's offline ones) it searches the
// multiplier once, on them. Writes curve.csv (a row per evaluation) and refreshes.csv whole
// at the end, then K.csv, statistics/ (the design's own; frozen ones are the caller's to
// write) and K.json into `dir`. `t0`: when the training began.
TrainingOutcome TrainExact(const TrainingScenario& s, const LinearizedCase& lc,
                           const Eigen::MatrixXd& pattern, const std::filesystem::path& dir,
                           Eigen::MatrixXd k, std::unique_ptr<GapPool> gaps,
                           const PerturbationStatistics* frozen, const ProgressFn& progress,
                           std::chrono::steady_clock::time_point t0);

}  // namespace wadc
