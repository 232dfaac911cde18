// What a training scenario poses: its design model, the disturbances of an iteration, the
// gap pool of the risk's statistics, the exact design problem, and the gains it names.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/control/rollout.hpp"
#include "core/learning/exact_design.hpp"
#include "core/learning/gap_statistics.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc {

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
GapPool ScenarioGapPool(const TrainingScenario& s, const LinearizedCase& lc,
                        const Eigen::MatrixXd& k);
// The statistics of xi' under gain k on a pool: at the reference gain, the paper's offline ones.
PerturbationStatistics StatisticsAt(const TrainingScenario& s, const LinearizedCase& lc,
                                    const GapPool& pool, const Eigen::MatrixXd& k);
// The scenario's initial gain, checked against the design's WAMS pattern (InputError); K = 0
// when it names none, allowed only without iterations, and a start SGDmax iterates from must
// stabilize A - B K.
Eigen::MatrixXd InitialGain(const TrainingScenario& s, const LinearizedCase& lc,
                            const Eigen::MatrixXd& pattern);
// The gain the statistics' rollouts run under: risk.statistics.gain, else the initial gain.
Eigen::MatrixXd StatisticsReferenceGain(const TrainingScenario& s, const LinearizedCase& lc);
// The design problem of the exact optimizer for a scenario (Q, R, Sigma0, T) on `gaps`.
DesignProblem ScenarioProblem(const TrainingScenario& s, const LinearModel& lin, int num_generators,
                              const GapPool* gaps);

}  // namespace wadc
