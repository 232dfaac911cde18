// SGDmax (Algorithm 1) on a training scenario, with checkpoints: one of Train's two drivers
// (core/learning/training.hpp).
#pragma once

#include <Eigen/Dense>
#include <chrono>
#include <filesystem>

#include "core/learning/sgdmax.hpp"
#include "core/learning/training.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc {

// Iterations `first` ... of SGDmax on `objective` from gain k (a checkpoint's with
// `resume`): curve.csv a row per iteration (its rows before `first` kept on resume), a
// checkpoint every checkpoint_every iterations and at the last, then K.csv and K.json into
// `dir`. `t0`: when the training began.
TrainingOutcome TrainSgdmax(const TrainingScenario& s, const Eigen::MatrixXd& pattern,
                            const std::filesystem::path& dir, Objective& objective,
                            Eigen::MatrixXd k, long first, bool resume, const ProgressFn& progress,
                            std::chrono::steady_clock::time_point t0);

}  // namespace wadc
