#include "core/learning/channel_statistics.hpp"

#include <algorithm>
#include <string>

#include "core/control/structured_gain.hpp"
#include "core/control/wams_channel.hpp"
#include "core/error.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "core/parallel.hpp"
#include "core/seeding.hpp"

namespace wadc {

WindowCost ChannelRollout(const LinearModel& lin, const Case& c, const TrainingScenario& s,
                          const WindowSpec& spec, const Eigen::MatrixXd& k, std::uint64_t run_seed,
                          Eigen::MatrixXd* perturbation) {
  const int ng = static_cast<int>(c.generators.size());
  WamsChannel channel(ControlNodes(c, k.rows() > ng),
                      SampleChannel(ng, s.statistics_max_delay_s, s.step_s, s.statistics_loss,
                                    DeriveSeed(run_seed, 1)),
                      ng);
  const Disturbance d = SampleDisturbances(lin, ng, s, DeriveSeed(run_seed, 2)).front();
  const WindowCost cost = RolloutThroughChannel(spec, k, d, channel, perturbation);
  // xi' = xi + the channel's
  if (perturbation != nullptr && d.noise.cols() > 0) *perturbation += d.noise;
  return cost;
}

PerturbationStatistics EstimatePerturbation(const LinearModel& lin, const Case& c,
                                            const TrainingScenario& s, const Eigen::MatrixXd& k,
                                            std::uint64_t seed) {
  const int ng = static_cast<int>(c.generators.size());
  TrainingScenario one = s;
  one.initial_states = 1;
  TrainingObjective objective(lin, ng, one, nullptr);
  const WindowSpec& spec = objective.spec();
  std::vector<Eigen::MatrixXd> runs(s.statistics_runs);
  std::vector<char> diverged(s.statistics_runs, 0);
  // Streams apart from the training iterations' and from each other (channel, disturbance).
  const std::uint64_t statistics_seed = DeriveSeed(seed, kStatisticsSalt);
  ParallelFor(s.statistics_runs, s.sgdmax.threads, [&](int n) {
    const std::uint64_t run_seed = DeriveSeed(statistics_seed, static_cast<std::uint64_t>(n));
    diverged[n] = ChannelRollout(lin, c, one, spec, k, run_seed, &runs[n]).diverged;
  });
  const auto bad = std::find(diverged.begin(), diverged.end(), 1);
  if (bad != diverged.end()) {
    throw SolverError("statistics of xi': the gain diverges through the channel (run " +
                      std::to_string(bad - diverged.begin()) + ", delays up to " +
                      std::to_string(s.statistics_max_delay_s) + " s, loss " +
                      std::to_string(s.statistics_loss) + ")");
  }
  return StatisticsOfRuns(s, ng, runs);
}

Eigen::MatrixXd PerturbationSamples(const LinearModel& lin, const Eigen::MatrixXd& k,
                                    const Eigen::MatrixXd& states, int first) {
  const Eigen::Index n = states.cols() - 1 - first;
  if (n < 1) {
    throw InputError("PerturbationSamples: a trajectory of " + std::to_string(states.cols()) +
                     " steps");
  }
  const Eigen::MatrixXd closed = lin.a - lin.b.leftCols(k.rows()) * k;
  return states.middleCols(first + 1, n) - closed * states.middleCols(first, n);
}

PerturbationStatistics StatisticsOfRuns(const TrainingScenario& s, int num_generators,
                                        const std::vector<Eigen::MatrixXd>& runs) {
  if (runs.empty()) {
    throw InputError("StatisticsOfRuns: no runs to estimate the statistics of xi' from");
  }
  Eigen::Index columns = 0;
  for (const Eigen::MatrixXd& r : runs) columns += r.cols();
  Eigen::MatrixXd samples(runs.front().rows(), columns);
  Eigen::Index c = 0;
  for (const Eigen::MatrixXd& r : runs) {
    samples.middleCols(c, r.cols()) = r;
    c += r.cols();
  }
  return EstimateStatistics(samples, s.q_per_generator.replicate(num_generators, 1));
}

}  // namespace wadc
