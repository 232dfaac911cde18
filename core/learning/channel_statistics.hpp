// The statistics of xi' = xi - B beta (eq. 7) from rollouts of the linear plant through
// sampled WAMS channels: what the channel does to the delay-free closed loop.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/control/rollout.hpp"
#include "core/control/window_cost.hpp"
#include "core/io/case.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc {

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

// xi'_t = x_{t+1} - (A - B K) x_t along a trajectory of the linear plant (`states`: a
// column per step, x_0 first), for t = first ... T-2: what the channel did to the delay-free
// closed loop (eq. 7).
Eigen::MatrixXd PerturbationSamples(const LinearModel& lin, const Eigen::MatrixXd& k,
                                    const Eigen::MatrixXd& states, int first);
// The statistics of xi' from the samples of several runs, with the scenario's Q.
PerturbationStatistics StatisticsOfRuns(const TrainingScenario& s, int num_generators,
                                        const std::vector<Eigen::MatrixXd>& runs);

}  // namespace wadc
