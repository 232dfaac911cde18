#include "core/learning/training.hpp"

#include <chrono>
#include <filesystem>

#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/learning/checkpoint.hpp"
#include "core/learning/exact_training.hpp"
#include "core/learning/gap_statistics.hpp"
#include "core/learning/sgdmax_training.hpp"
#include "core/learning/statistics_file.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"

namespace wadc {

TrainingOutcome Train(const TrainingScenario& s, const std::string& run_dir, bool resume,
                      const ProgressFn& progress, const DistributeFn& distribute) {
  const auto t0 = std::chrono::steady_clock::now();
  const LinearizedCase lc = DesignModel(s);
  const int ng = static_cast<int>(lc.grid.generators.size());
  const Eigen::MatrixXd pattern = CommunicationPattern(lc.grid, s.with_vscs);
  const std::filesystem::path dir(run_dir);
  std::filesystem::create_directories(dir);

  Eigen::MatrixXd k = InitialGain(s, lc, pattern);
  long first = 0;
  if (resume) {
    Checkpoint checkpoint = ReadCheckpoint(dir);
    if (checkpoint.k.rows() != pattern.rows() || checkpoint.k.cols() != pattern.cols()) {
      throw InputError(checkpoint.gain_file + ": gain of the wrong shape for this design");
    }
    first = checkpoint.next_iteration;
    k = std::move(checkpoint.k);
  }

  // The risk's statistics follow the gain through the gap pool of the reference gain (rebuilt
  // from the scenario on resume: it is deterministic), or are frozen: given, or taken offline
  // from that pool once.
  std::unique_ptr<PerturbationStatistics> frozen;
  std::unique_ptr<GapPool> gaps;
  if (!s.statistics_dir.empty()) {
    if (s.statistics_offline) {
      throw InputError(s.file + ": risk.statistics.offline: the statistics are given (" +
                       s.statistics_dir + "); drop one of the two");
    }
    frozen = std::make_unique<PerturbationStatistics>(LoadStatistics(s.statistics_dir));
  } else {
    const Eigen::MatrixXd k_ref = StatisticsReferenceGain(s, lc);
    if (!k_ref.isZero()) gaps = std::make_unique<GapPool>(ScenarioGapPool(s, lc, k_ref));
    if (gaps && s.statistics_offline) {
      frozen = std::make_unique<PerturbationStatistics>(StatisticsAt(s, lc, *gaps, k_ref));
      gaps.reset();
    }
  }
  if (frozen) SaveStatistics((dir / "statistics").string(), *frozen);
  if (s.exact_design) {
    if (resume) {
      throw InputError(s.file +
                       ": optimizer: lbfgs keeps no checkpoints (a design takes a "
                       "minute or two); train it again");
    }
    if (!s.statistics_dir.empty()) {
      throw InputError(s.file +
                       ": optimizer: lbfgs reads eq. 10 with a zero-mean perturbation; give "
                       "frozen statistics by risk.statistics.offline, not --statistics");
    }
    if (!gaps && !frozen) {
      throw InputError(s.file + ": optimizer: lbfgs needs a reference gain for the statistics");
    }
    return TrainExact(s, lc, pattern, dir, k, std::move(gaps), frozen.get(), progress, t0);
  }
  TrainingObjective local(lc.linear, ng, s, frozen.get(), gaps.get());
  // Workers rebuild the pool from the scenario; empty statistics say so.
  const std::unique_ptr<Objective> distributed =
      distribute ? distribute(local, frozen ? *frozen : PerturbationStatistics{}) : nullptr;
  Objective& objective = distributed ? *distributed : local;
  return TrainSgdmax(s, pattern, dir, objective, std::move(k), first, resume, progress, t0);
}

}  // namespace wadc
