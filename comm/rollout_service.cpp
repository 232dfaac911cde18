#include "comm/rollout_service.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <set>

#include "comm/endpoints.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "core/small_signal.hpp"

namespace wadc::comm {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kTrainerName = "trainer";
// A worker's status message: it tells the trainer's workers from a run's agents that share
// the domain.
constexpr const char* kWorkerRole = "rollout worker";
constexpr auto kPoll = std::chrono::milliseconds(100);
// No result for this long while requests are pending: the workers they wait on are taken
// for gone and their requests go to the others. A rollout takes milliseconds, so a live
// worker is never this late; one taken for gone by mistake serves again when it answers.
constexpr double kSilenceBeforeReassignS = 5.0;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string TrainingFingerprint(const TrainingScenario& s) {
  return FileFnv1a64({s.file, s.case_file});
}

void WriteStatus(StatusWriter& writer, const std::string& agent, msg::AgentState state,
                 const std::string& message) {
  msg::AgentStatus st;
  st.agent(agent);
  st.state(state);
  st.message(message);
  writer.Write(st);
}

msg::TrainingSetup SetupMessage(const TrainingScenario& s, const PerturbationStatistics& stats) {
  msg::TrainingSetup m;
  m.trainer(kTrainerName);
  m.scenario_fnv1a64(TrainingFingerprint(s));
  m.states(static_cast<std::uint16_t>(stats.mean.size()));
  m.xi_mean(std::vector<double>(stats.mean.data(), stats.mean.data() + stats.mean.size()));
  m.xi_w(std::vector<double>(stats.w.data(), stats.w.data() + stats.w.size()));
  m.xi_m3(std::vector<double>(stats.m3.data(), stats.m3.data() + stats.m3.size()));
  m.xi_m4(stats.m4);
  return m;
}

PerturbationStatistics StatisticsOf(const msg::TrainingSetup& m) {
  const Eigen::Index n = m.states();
  if (static_cast<Eigen::Index>(m.xi_mean().size()) != n ||
      static_cast<Eigen::Index>(m.xi_w().size()) != n * n ||
      static_cast<Eigen::Index>(m.xi_m3().size()) != n) {
    throw InputError("wadc/train/setup: statistics of inconsistent sizes for " +
                     std::to_string(n) + " states");
  }
  PerturbationStatistics s;
  s.mean = Eigen::Map<const Eigen::VectorXd>(m.xi_mean().data(), n);
  s.w = Eigen::Map<const Eigen::MatrixXd>(m.xi_w().data(), n, n);
  s.m3 = Eigen::Map<const Eigen::VectorXd>(m.xi_m3().data(), n);
  s.m4 = m.xi_m4();
  return s;
}

msg::RolloutResult ResultMessage(std::uint64_t request, const std::string& worker,
                                 const Evaluation& e) {
  msg::RolloutResult r;
  r.request(request);
  r.worker(worker);
  r.state_cost(e.cost.state_cost);
  r.input_cost(e.cost.input_cost);
  r.risk_form(e.cost.risk_form);
  r.diverged(e.cost.diverged);
  r.risk(e.risk);
  r.lambda(e.lagrangian.lambda);
  r.lagrangian(e.lagrangian.value);
  return r;
}

Evaluation EvaluationOf(const msg::RolloutResult& r) {
  Evaluation e;
  e.cost.state_cost = r.state_cost();
  e.cost.input_cost = r.input_cost();
  e.cost.risk_form = r.risk_form();
  e.cost.diverged = r.diverged();
  e.risk = r.risk();
  e.lagrangian.lambda = r.lambda();
  e.lagrangian.value = r.lagrangian();
  return e;
}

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
    WriteStatus(dds_->status, kTrainerName, msg::kAgentDone, "training finished");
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
  struct Endpoints {
    explicit Endpoints(const RolloutServiceOptions& o)
        : node(kTrainerName, o.domain_id, o.profile_files),
          setup(node, topic::kTrainSetup, topic::kTrainSetup),
          requests(node, topic::kTrainRequest, topic::kTrainRequest),
          results(node, topic::kTrainResult, topic::kTrainResult),
          status(node, topic::kStatus, topic::kStatus),
          statuses(node, topic::kStatus, topic::kStatus) {
      waiter.Attach(results);
      waiter.Attach(statuses);
    }
    DdsNode node;
    SetupWriter setup;
    RequestWriter requests;
    ResultReader results;
    StatusWriter status;
    StatusReader statuses;
    DataWaiter waiter;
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
        throw std::runtime_error("trainer: " + std::to_string(ready.size()) + " of " +
                          std::to_string(options_.workers) + " rollout workers ready after " +
                          std::to_string(options_.startup_timeout_s) +
                          " s (start them with `trainer worker SCENARIO --name worker-N`)");
      }
      dds_->waiter.Wait(kPoll);
      for (const msg::AgentStatus& st : dds_->statuses.Take()) {
        if (st.agent() == kTrainerName) continue;
        if (st.state() == msg::kAgentFailed) ThrowFailed(st);
        if (st.state() == msg::kAgentReady && st.message() == kWorkerRole) ready.insert(st.agent());
      }
    }
    workers_.assign(ready.begin(), ready.end());
    spdlog::info("trainer: rollout workers {}", fmt::join(workers_, ", "));
  }

  [[noreturn]] static void ThrowFailed(const msg::AgentStatus& st) {
    throw std::runtime_error("trainer: rollout worker " + st.agent() + " failed: " + st.message());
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
      if (!ours && st.state() == msg::kAgentReady && st.message() == kWorkerRole) joining_.insert(st.agent());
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
      throw std::runtime_error(fmt::format("trainer: iteration {}: no rollout worker left ({} {})",
                                           iteration_, fmt::join(gone, ", "), how));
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
    throw std::runtime_error(fmt::format(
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

// The worker's side: its own objective on the scenario's linear model and the trainer's
// statistics.
class RolloutWorker {
 public:
  RolloutWorker(const TrainingScenario& s, const std::string& name,
                const RolloutServiceOptions& options)
      : s_(s),
        name_(name),
        options_(options),
        node_(name, options.domain_id, options.profile_files),
        setup_(node_, topic::kTrainSetup, topic::kTrainSetup),
        requests_(node_, topic::kTrainRequest, topic::kTrainRequest),
        results_(node_, topic::kTrainResult, topic::kTrainResult),
        status_(node_, topic::kStatus, topic::kStatus) {
    waiter_.Attach(setup_);
    waiter_.Attach(requests_);
  }

  void Run() {
    try {
      const std::optional<PerturbationStatistics> stats = AwaitSetup();
      if (!stats) return;
      const LinearizedCase lc = LinearizeCase(LoadCase(s_.case_file), ModelOrder::kFourth,
                                              ExciterChoice::kPaper, s_.step_s);
      // Empty statistics: they follow the gain; the pool is rebuilt from the scenario, as the
      // trainer's (it is deterministic in the scenario's seed).
      const bool follow = stats->mean.size() == 0;
      const GapPool gaps =
          follow ? ScenarioGapPool(s_, lc, StatisticsReferenceGain(s_, lc)) : GapPool{};
      TrainingObjective objective(lc.linear, static_cast<int>(lc.grid.generators.size()), s_,
                                  follow ? nullptr : &*stats, follow ? &gaps : nullptr);
      WriteStatus(status_, name_, msg::kAgentReady, kWorkerRole);
      spdlog::info("{}: serving rollouts", name_);
      Serve(objective);
      // Stopped while the trainer still counts on it: the trainer gives this worker's
      // requests to the others at once, rather than after a silence.
      if (StopRequested() && !TrainerGone()) {
        WriteStatus(status_, name_, msg::kAgentDone, "stopped by a signal");
        status_.AwaitDelivery(kLastStatusTimeout);
      }
    } catch (const std::exception& e) {
      WriteStatus(status_, name_, msg::kAgentFailed, e.what());
      status_.AwaitDelivery(kLastStatusTimeout);
      throw;
    }
  }

 private:
  // The trainer's statistics, once its scenario is known to be ours; none when stopped.
  std::optional<PerturbationStatistics> AwaitSetup() {
    const auto t0 = Clock::now();
    while (!StopRequested()) {
      if (SecondsSince(t0) > options_.startup_timeout_s) {
        throw std::runtime_error(name_ + ": no trainer on domain " + std::to_string(options_.domain_id) +
                          " after " + std::to_string(options_.startup_timeout_s) + " s");
      }
      waiter_.Wait(kPoll);
      for (const msg::TrainingSetup& m : setup_.Take()) {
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
      waiter_.Wait(kPoll);
      for (const msg::RolloutRequest& r : requests_.Take()) {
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
                           std::to_string(r.gain().size()) + " entries in " +
                           std::to_string(rows) + " rows");
        }
        const Eigen::Map<const Eigen::MatrixXd> k(r.gain().data(), rows,
                                                  static_cast<Eigen::Index>(r.gain().size()) / rows);
        msg::RolloutResult result = ResultMessage(r.request(), name_, objective.Evaluate(k));
        results_.Write(result);
        ++served;
      }
    }
    spdlog::info("{}: served {} rollouts", name_, served);
  }

  // The trainer's participant left (its setup writer unmatched). A worker reads no statuses:
  // with a status reader of its own, its status writer would match that reader, and a
  // last status would count as delivered before the trainer had it.
  bool TrainerGone() {
    if (setup_.matched() > 0) trainer_seen_ = true;
    return trainer_seen_ && setup_.matched() == 0;
  }

  const TrainingScenario& s_;
  std::string name_;
  RolloutServiceOptions options_;
  DdsNode node_;
  SetupReader setup_;
  RequestReader requests_;
  ResultWriter results_;
  StatusWriter status_;
  DataWaiter waiter_;
  bool trainer_seen_ = false;
};

}  // namespace

std::vector<std::string> TrainingProfileFiles(const std::string& participant_file) {
  return {ProfileFileOr(participant_file, "participant-loopback.xml"),
          ProfileFileOr("", "topics.xml")};
}

DistributeFn DistributeOverDds(const TrainingScenario& s, const RolloutServiceOptions& options) {
  return [s, options](Objective& local, const PerturbationStatistics& stats) {
    return std::unique_ptr<Objective>(std::make_unique<RolloutClient>(local, stats, s, options));
  };
}

void RunRolloutWorker(const TrainingScenario& s, const std::string& name,
                      const RolloutServiceOptions& options) {
  RolloutWorker(s, name, options).Run();
}

}  // namespace wadc::comm
