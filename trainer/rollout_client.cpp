// The trainer's side of the rollout service (rollout_service.hpp).
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <set>

#include "comm/comm_error.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "trainer/rollout_service.hpp"
#include "trainer/rollout_wire.hpp"

namespace wadc::trainer {
namespace {

using comm::StatusReader;
using comm::StopRequested;
namespace topic = comm::topic;

// No result for this long while requests are pending: the workers they wait on are taken
// for gone and their requests go to the others. A rollout takes milliseconds, so a live
// worker is never this late; one taken for gone by mistake serves again when it answers.
constexpr double kSilenceBeforeReassignS = 5.0;

// The trainer's side: the endpoints live behind a pointer, since evaluating (a const
// operation of the objective) writes and takes samples.
class RolloutClient final : public Objective {
  using Pending = std::map<std::uint64_t, msg::RolloutRequest>;  // by request number

 public:
  RolloutClient(Objective& local, const PerturbationStatistics& stats, const TrainingScenario& s,
                const RolloutServiceOptions& options)
      : local_(local), options_(options), dds_(std::make_unique<Endpoints>(options)) {
    msg::TrainingSetup setup = SetupMessage(s, stats);
    dds_->setup.Write(setup);
    WaitForWorkers();
  }
  ~RolloutClient() override {
    WriteStatus(dds_->status, kTrainerName, msg::kRoleTrainer, msg::kAgentDone, "training finished");
  }

  void BeginIteration(std::uint64_t seed, long iteration) override {
    local_.BeginIteration(seed, iteration);
    seed_ = seed;
    iteration_ = iteration;
  }
  Evaluation Evaluate(const Eigen::MatrixXd& k) const override { return local_.Evaluate(k); }
  Evaluation EvaluateExpected(const Eigen::MatrixXd& k) const override {
    return local_.EvaluateExpected(k);
  }
  bool Admissible(const Eigen::MatrixXd& k) const override { return local_.Admissible(k); }
  Eigen::MatrixXd ExactGradient(const Eigen::MatrixXd& k, double lambda) const override {
    return local_.ExactGradient(k, lambda);
  }

  // A worker's results depend only on the request (gain, iteration, seed), so requests
  // of a worker that left can go to any other with the same outcome.
  std::vector<Evaluation> EvaluateAll(const std::vector<Eigen::MatrixXd>& gains,
                                      int /*threads: the workers'*/) const override {
    const std::uint64_t first = dds_->next_request;
    Pending pending;
    for (std::size_t s = 0; s < gains.size(); ++s) {
      msg::RolloutRequest r;
      r.request(dds_->next_request++);
      r.worker(workers_[s % workers_.size()]);
      r.iteration(static_cast<std::uint32_t>(iteration_));
      r.seed(seed_);
      r.rows(static_cast<std::uint16_t>(gains[s].rows()));
      r.gain(std::vector<double>(gains[s].data(), gains[s].data() + gains[s].size()));
      dds_->requests.Write(r);
      pending.emplace(r.request(), std::move(r));
    }
    std::vector<Evaluation> out(gains.size());
    auto progress = Clock::now();
    while (!pending.empty()) {
      if (StopRequested()) throw std::runtime_error("trainer: stopped by a signal");
      dds_->waiter.Wait(kPoll);
      for (const msg::RolloutResult& r : dds_->results.Take()) {
        Readmit(r.worker());
        if (pending.erase(r.request()) == 0) continue;  // an earlier iteration's, or a repeat
        out[r.request() - first] = EvaluationOf(r);
        progress = Clock::now();
      }
      const std::set<std::string> left = TakeWorkerStatuses();
      if (!left.empty()) Reassign(pending, left, "left");
      if (pending.empty()) break;
      if (SecondsSince(progress) > options_.result_timeout_s) ThrowSilent(pending);
      const std::set<std::string> silent = WorkersOf(pending);
      if (SecondsSince(progress) > kSilenceBeforeReassignS && silent.size() < workers_.size()) {
        Reassign(pending, silent, "went silent");
        progress = Clock::now();
      }
    }
    return out;
  }

 private:
  // The trainer also reads the statuses: its workers' ready, done and failed.
  struct Endpoints : TrainerEndpoints {
    explicit Endpoints(const RolloutServiceOptions& o)
        : TrainerEndpoints(kTrainerName, o.domain_id, o.profile_files, {o.security_dir}),
          statuses(participant, topic::kStatus, topic::kStatus) {
      waiter.Attach(results);
      waiter.Attach(statuses);
    }
    StatusReader statuses;
    std::uint64_t next_request = 0;
  };

  // Until `workers` workers are ready and matched on both the request and the result topic.
  void WaitForWorkers() {
    const auto t0 = Clock::now();
    std::set<std::string> ready;
    spdlog::info("trainer: waiting for {} rollout worker(s) on domain {}", options_.workers,
                 options_.domain_id);
    while (static_cast<int>(ready.size()) < options_.workers ||
           dds_->requests.matched() < options_.workers || dds_->results.matched() < options_.workers) {
      if (StopRequested()) throw std::runtime_error("trainer: stopped by a signal");
      if (SecondsSince(t0) > options_.startup_timeout_s) {
        throw comm::CommunicationError(
            "trainer: " + std::to_string(ready.size()) + " of " + std::to_string(options_.workers) +
            " rollout workers ready after " + std::to_string(options_.startup_timeout_s) +
            " s (start them with `trainer worker SCENARIO --name worker-N`)");
      }
      dds_->waiter.Wait(kPoll);
      for (const msg::AgentStatus& st : dds_->statuses.Take()) {
        if (st.agent() == kTrainerName) continue;
        if (st.state() == msg::kAgentFailed) ThrowFailed(st);
        if (st.state() == msg::kAgentReady && st.role() == msg::kRoleRolloutWorker) ready.insert(st.agent());
      }
    }
    workers_.assign(ready.begin(), ready.end());
    spdlog::info("trainer: rollout workers {}", fmt::join(workers_, ", "));
  }

  [[noreturn]] static void ThrowFailed(const msg::AgentStatus& st) {
    throw comm::CommunicationError("trainer: rollout worker " + st.agent() +
                                   " failed: " + st.message());
  }

  // During the iterations: the training's workers that said they stopped; a failed one stops
  // the training, naming it. A worker that says it is ready (a new one, or one that left
  // and came back) joins once the trainer's endpoints have matched it. Others on the domain
  // (a run's agents) are not the training's business. Taken all the same, or the waiter
  // would wake at once for every status sample left unread.
  std::set<std::string> TakeWorkerStatuses() const {
    std::set<std::string> left;
    for (const msg::AgentStatus& st : dds_->statuses.Take()) {
      const bool ours = std::find(workers_.begin(), workers_.end(), st.agent()) != workers_.end();
      if (!ours && st.state() == msg::kAgentReady && st.role() == msg::kRoleRolloutWorker) {
        joining_.insert(st.agent());
      }
      if (!ours) continue;
      if (st.state() == msg::kAgentFailed) ThrowFailed(st);
      if (st.state() == msg::kAgentDone) left.insert(st.agent());
    }
    AdmitJoining();
    return left;
  }

  // Requests addressed to a worker whose reader the trainer's writer has not matched yet
  // would be lost: a joiner waits for one more match on both topics than there are workers.
  void AdmitJoining() const {
    const auto serving = static_cast<int>(workers_.size());
    if (joining_.empty() || dds_->requests.matched() <= serving || dds_->results.matched() <= serving) return;
    const std::string worker = *joining_.begin();
    joining_.erase(joining_.begin());
    dropped_.erase(worker);
    workers_.push_back(worker);
    spdlog::info("trainer: rollout worker {} joins", worker);
  }

  static std::set<std::string> WorkersOf(const Pending& pending) {
    std::set<std::string> workers;
    for (const auto& [request, r] : pending) workers.insert(r.worker());
    return workers;
  }

  // A worker taken for gone that answers after all serves again.
  void Readmit(const std::string& worker) const {
    if (dropped_.erase(worker) == 0) return;
    workers_.push_back(worker);
    spdlog::info("trainer: rollout worker {} answers again", worker);
  }

  // The pending requests of `gone` to the workers left, in turn; the training stops when
  // none is left.
  void Reassign(Pending& pending, const std::set<std::string>& gone, const char* how) const {
    std::erase_if(workers_, [&](const std::string& w) { return gone.count(w) > 0; });
    dropped_.insert(gone.begin(), gone.end());
    if (workers_.empty()) {
      throw comm::CommunicationError(fmt::format(
          "trainer: iteration {}: no rollout worker left ({} {})", iteration_, fmt::join(gone, ", "), how));
    }
    std::size_t moved = 0;
    for (auto& [request, r] : pending) {
      if (gone.count(r.worker()) == 0) continue;
      r.worker(workers_[moved++ % workers_.size()]);
      dds_->requests.Write(r);
    }
    spdlog::warn("trainer: iteration {}: rollout worker(s) {} {}; {} request(s) go to {}", iteration_,
                 fmt::join(gone, ", "), how, moved, fmt::join(workers_, ", "));
  }

  [[noreturn]] void ThrowSilent(const Pending& pending) const {
    const std::set<std::string> silent = WorkersOf(pending);
    throw comm::CommunicationError(fmt::format(
        "trainer: iteration {}: {} request(s) unanswered for {} s by rollout worker(s) {}",
        iteration_, pending.size(), options_.result_timeout_s, fmt::join(silent, ", ")));
  }

  Objective& local_;
  RolloutServiceOptions options_;
  std::unique_ptr<Endpoints> dds_;
  // The workers serving, and those taken for gone: Evaluate* are const, but a worker that
  // leaves is dropped.
  mutable std::vector<std::string> workers_;
  mutable std::set<std::string> dropped_;
  mutable std::set<std::string> joining_;  // ready, not yet matched
  std::uint64_t seed_ = 0;
  long iteration_ = 0;
};

}  // namespace

std::vector<std::string> TrainingProfileFiles(const std::string& participant_file) {
  return {comm::ProfileFileOr(participant_file, "participant-loopback.xml"),
          comm::ProfileFileOr("", "topics.xml")};
}

DistributeFn DistributeOverDds(const TrainingScenario& s, const RolloutServiceOptions& options) {
  return [s, options](Objective& local, const PerturbationStatistics& stats) {
    return std::unique_ptr<Objective>(std::make_unique<RolloutClient>(local, stats, s, options));
  };
}

}  // namespace wadc::trainer
