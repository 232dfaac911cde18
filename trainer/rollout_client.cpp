// The trainer's side of the rollout service (rollout_service.hpp).
#include <spdlog/spdlog.h>

#include <algorithm>

#include "comm/comm_error.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "process/worker_pool.hpp"
#include "process/worker_status.hpp"
#include "trainer/rollout_service.hpp"
#include "trainer/rollout_wire.hpp"

namespace wadc::trainer {
namespace {

using comm::StatusReader;
using comm::StopRequested;
namespace topic = comm::topic;

// The trainer also reads the statuses: its workers' ready, done and failed.
struct Endpoints : TrainerEndpoints {
  explicit Endpoints(const RolloutServiceOptions& o)
      : TrainerEndpoints(kTrainerName, o.domain_id, o.profile_files, {o.security_dir},
                         kTrainTopics),
        statuses(participant, topic::kStatus, topic::kStatus) {
    waiter.Attach(statuses);
  }
  StatusReader statuses;
};

process::WorkerPoolOptions PoolOptionsOf(const RolloutServiceOptions& o) {
  process::WorkerPoolOptions pool;
  pool.client = kTrainerName;
  pool.kind = "rollout worker";
  pool.how_to_start = "start them with `trainer worker SCENARIO --name worker-N`";
  pool.workers = o.workers;
  pool.startup_timeout_s = o.startup_timeout_s;
  pool.result_timeout_s = o.result_timeout_s;
  return pool;  // an iteration's M requests go out at once
}

// The pool's view of the endpoints: an iteration's gains out as requests, their
// evaluations back in sample order.
class RolloutLink final : public process::WorkerLink {
 public:
  explicit RolloutLink(const RolloutServiceOptions& options) : dds_(options) {}

  Endpoints& dds() { return dds_; }
  // The batch the pool runs next: the gains to evaluate and where their evaluations go.
  void Begin(const std::vector<Eigen::MatrixXd>& gains, std::vector<Evaluation>& out,
             std::uint64_t seed, long iteration) {
    gains_ = &gains, out_ = &out, seed_ = seed, iteration_ = iteration;
  }
  // The training started: a worker that fails now stops it only if it serves.
  void Started() { started_ = true; }

  void Send(std::uint64_t request, std::size_t job, const std::string& worker) override {
    const Eigen::MatrixXd& k = (*gains_)[job];
    msg::RolloutRequest r;
    r.request(request);
    r.worker(worker);
    r.iteration(static_cast<std::uint32_t>(iteration_));
    r.seed(seed_);
    r.rows(static_cast<std::uint16_t>(k.rows()));
    r.gain(std::vector<double>(k.data(), k.data() + k.size()));
    dds_.requests.Write(r);
  }

  // A failed worker stops the training, naming it: one that was to serve, or any before
  // the training started. Others on the domain (a run's agents) are not the training's
  // business, but are taken all the same, or the waiter would wake at once for every
  // status sample left unread.
  void Poll(process::WorkerPool& pool) override {
    if (StopRequested()) throw std::runtime_error("trainer: stopped by a signal");
    dds_.waiter.Wait(kPoll);
    for (const msg::RolloutResult& r : dds_.results.Take()) {
      if (const auto job = pool.Answered(r.request(), r.worker())) (*out_)[*job] = EvaluationOf(r);
    }
    for (const msg::AgentStatus& st : dds_.statuses.Take()) {
      if (st.role() != msg::kRoleRolloutWorker) continue;
      if (st.state() == msg::kAgentFailed && (!started_ || pool.Serves(st.agent()))) {
        throw comm::CommunicationError("trainer: rollout worker " + st.agent() +
                                       " failed: " + st.message());
      }
      pool.Said(st.agent(), process::SaysOf(st.state()), st.message());
    }
  }

  int Matched() const override { return std::min(dds_.requests.matched(), dds_.results.matched()); }

 private:
  Endpoints dds_;
  const std::vector<Eigen::MatrixXd>* gains_ = nullptr;
  std::vector<Evaluation>* out_ = nullptr;
  std::uint64_t seed_ = 0;
  long iteration_ = 0;
  bool started_ = false;
};

// The trainer's side: the endpoints and the pool live behind pointers, since evaluating
// (a const operation of the objective) writes and takes samples.
class RolloutClient final : public Objective {
 public:
  RolloutClient(Objective& local, const PerturbationStatistics& stats, const TrainingScenario& s,
                const RolloutServiceOptions& options)
      : local_(local),
        link_(std::make_unique<RolloutLink>(options)),
        pool_(std::make_unique<process::WorkerPool>(PoolOptionsOf(options))) {
    msg::TrainingSetup setup = SetupMessage(s, stats);
    link_->dds().setup.Write(setup);
    spdlog::info("trainer: waiting for {} rollout worker(s) on domain {}", options.workers,
                 options.domain_id);
    pool_->AwaitWorkers(*link_);
    link_->Started();
  }
  ~RolloutClient() override {
    WriteStatus(link_->dds().status, kTrainerName, msg::kRoleTrainer, msg::kAgentDone,
                "training finished");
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

  // A worker's results depend only on the request (gain, iteration, seed), so the pool
  // may give any request to any worker.
  std::vector<Evaluation> EvaluateAll(const std::vector<Eigen::MatrixXd>& gains,
                                      int /*threads: the workers'*/) const override {
    std::vector<Evaluation> out(gains.size());
    link_->Begin(gains, out, seed_, iteration_);
    pool_->Run(*link_, gains.size());
    return out;
  }

 private:
  Objective& local_;
  std::unique_ptr<RolloutLink> link_;
  std::unique_ptr<process::WorkerPool> pool_;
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
