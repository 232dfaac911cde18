// The worker's side of the rollout service (rollout_service.hpp).
#include <spdlog/spdlog.h>

#include <optional>

#include "comm/comm_error.hpp"
#include "comm/stop_signal.hpp"
#include "core/analysis/small_signal.hpp"
#include "core/error.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "process/permissions.hpp"
#include "trainer/rollout_service.hpp"
#include "trainer/rollout_wire.hpp"

namespace wadc::trainer {
namespace {

using comm::kLastStatusTimeout;
using comm::StopRequested;

// The worker's side: its own objective on the scenario's linear model and the trainer's
// statistics.
class RolloutWorker {
 public:
  RolloutWorker(const TrainingScenario& s, const std::string& name,
                const RolloutServiceOptions& options)
      : s_(s),
        name_(name),
        options_(options),
        dds_(name, options.domain_id, options.profile_files,
             {options.security_dir, process::TrainerWorkerIdentity(name)}, kTrainTopics) {}

  void Run() {
    try {
      const std::optional<PerturbationStatistics> stats = AwaitSetup();
      if (!stats) return;
      const LinearizedCase lc = DesignModel(s_);
      // Empty statistics: they follow the gain; the pool is rebuilt from the scenario, as the
      // trainer's (it is deterministic in the scenario's seed).
      const bool follow = stats->mean.size() == 0;
      const GapPool gaps =
          follow ? ScenarioGapPool(s_, lc, StatisticsReferenceGain(s_, lc)) : GapPool{};
      TrainingObjective objective(lc.linear, static_cast<int>(lc.grid.generators.size()), s_,
                                  follow ? nullptr : &*stats, follow ? &gaps : nullptr);
      Say(msg::kAgentReady, "");
      spdlog::info("{}: serving rollouts", name_);
      Serve(objective);
      // Stopped while the trainer still counts on it: the trainer gives this worker's
      // requests to the others at once, rather than after a silence.
      if (StopRequested() && !TrainerGone()) {
        Say(msg::kAgentDone, "stopped by a signal");
        dds_.status.AwaitDelivery(kLastStatusTimeout);
      }
    } catch (const std::exception& e) {
      Say(msg::kAgentFailed, e.what());
      dds_.status.AwaitDelivery(kLastStatusTimeout);
      throw;
    }
  }

 private:
  void Say(msg::AgentState state, const std::string& message) {
    WriteStatus(dds_.status, name_, msg::kRoleRolloutWorker, state, message);
  }

  // The trainer's statistics, once its scenario is known to be ours; none when stopped.
  std::optional<PerturbationStatistics> AwaitSetup() {
    const auto t0 = Clock::now();
    while (!StopRequested()) {
      if (SecondsSince(t0) > options_.startup_timeout_s) {
        throw comm::CommunicationError(name_ + ": no trainer on domain " +
                                       std::to_string(options_.domain_id) + " after " +
                                       std::to_string(options_.startup_timeout_s) + " s");
      }
      dds_.waiter.Wait(kPoll);
      for (const msg::TrainingSetup& m : dds_.setup.Take()) {
        if (m.scenario_fnv1a64() != TrainingFingerprint(s_)) {
          throw InputError(name_ + ": " + s_.file + " (with " + s_.case_file +
                           ") is not the training scenario of the trainer (fingerprint " +
                           m.scenario_fnv1a64() + ", ours " + TrainingFingerprint(s_) + ")");
        }
        return StatisticsOf(m);
      }
    }
    return std::nullopt;
  }

  void Serve(TrainingObjective& objective) {
    long served = 0;
    bool drawn = false;
    std::uint64_t seed = 0;
    std::uint32_t iteration = 0;
    while (!StopRequested() && !TrainerGone()) {
      dds_.waiter.Wait(kPoll);
      for (const msg::RolloutRequest& r : dds_.requests.Take()) {
        if (r.worker() != name_) continue;
        if (!drawn || r.seed() != seed || r.iteration() != iteration) {
          seed = r.seed();
          iteration = r.iteration();
          objective.BeginIteration(seed, iteration);
          drawn = true;
        }
        const Eigen::Index rows = r.rows();
        if (rows == 0 || r.gain().size() % rows != 0) {
          throw InputError(name_ + ": request " + std::to_string(r.request()) + ": a gain of " +
                           std::to_string(r.gain().size()) + " entries in " + std::to_string(rows) +
                           " rows");
        }
        const Eigen::Map<const Eigen::MatrixXd> k(
            r.gain().data(), rows, static_cast<Eigen::Index>(r.gain().size()) / rows);
        msg::RolloutResult result = ResultMessage(r.request(), name_, objective.Evaluate(k));
        dds_.results.Write(result);
        ++served;
      }
    }
    spdlog::info("{}: served {} rollouts", name_, served);
  }

  // The trainer's participant left (its setup writer unmatched). A worker reads no statuses:
  // with a status reader of its own, its status writer would match that reader, and a
  // last status would count as delivered before the trainer had it.
  bool TrainerGone() {
    if (dds_.setup.matched() > 0) trainer_seen_ = true;
    return trainer_seen_ && dds_.setup.matched() == 0;
  }

  const TrainingScenario& s_;
  std::string name_;
  RolloutServiceOptions options_;
  WorkerEndpoints dds_;
  bool trainer_seen_ = false;
};

}  // namespace

void RunRolloutWorker(const TrainingScenario& s, const std::string& name,
                      const RolloutServiceOptions& options) {
  RolloutWorker(s, name, options).Run();
}

}  // namespace wadc::trainer
